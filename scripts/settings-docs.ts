/**
 * Writes the README's table of settings from the settings table (`npm run docs:settings`),
 * between its `<!-- settings -->` and `<!-- /settings -->` lines. A test checks the README holds
 * exactly what this writes.
 */
import { readFileSync, writeFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { settingsTable } from '../src/view/settings-docs.js';

const README = fileURLToPath(new URL('../README.md', import.meta.url));
const text = readFileSync(README, 'utf8');
const start = text.indexOf('<!-- settings -->\n');
const end = text.indexOf('<!-- /settings -->');
if (start < 0 || end < start)
  throw new Error('README.md: no <!-- settings --> ... <!-- /settings --> lines');
const next = `${text.slice(0, start)}<!-- settings -->\n${settingsTable()}${text.slice(end)}`;
writeFileSync(README, next);
console.log(
  next === text
    ? 'README.md: the settings table is up to date'
    : 'README.md: wrote the settings table',
);
