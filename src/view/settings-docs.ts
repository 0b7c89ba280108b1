/**
 * The settings table written for people: the CLI's `--help` lines and the README's table.
 */

import { FACES } from './setting-kinds.js';
import { SETTING_DEFAULTS, SETTING_KEYS, SETTINGS, settingOf, settingsFor } from './settings.js';

/** Words wrapped to `width` columns, every line after the first indented by `indent`. */
export function wrap(text: string, first: string, indent: number, width: number): string[] {
  const lines: string[] = [];
  let line = first;
  for (const word of text.split(' ')) {
    if (line.length + 1 + word.length > width && line.trim() !== '' && line.length > indent) {
      lines.push(line);
      line = ' '.repeat(indent) + word;
    } else {
      line = line.length === indent ? line + word : `${line} ${word}`;
    }
  }
  lines.push(line);
  return lines;
}

/**
 * `--help` lines for the CLI's settings: the flag and its placeholder, then the doc, the range
 * of a number and the default, wrapped to `width` columns.
 */
export function settingsHelp(indent = '  ', column = 32, width = 100): string {
  const lines: string[] = [];
  for (const key of settingsFor('cli')) {
    const s = settingOf(key);
    const left = `${indent}--${s.name} ${s.metavar}`;
    const shown = s.default === undefined ? '' : s.format(s.default);
    const range =
      s.property === 'number' && s.default !== undefined ? `, ${s.expected(SETTING_DEFAULTS)}` : '';
    const fallback = shown === '' || /\(default/.test(s.doc) ? '' : ` (default ${shown})`;
    const text = `${s.doc}${range}${fallback}`;
    if (left.length + 1 < column) lines.push(...wrap(text, left.padEnd(column - 1), column, width));
    else lines.push(left, ...wrap(text, ' '.repeat(column), column, width));
  }
  return `${lines.join('\n')}\n`;
}

/** The README's table of settings (Markdown), generated from the table. */
export function settingsTable(): string {
  const rows = SETTING_KEYS.map((key) => {
    const s = settingOf(key);
    const faces = FACES[SETTINGS[key].faces];
    const shown = s.default === undefined ? '' : `\`${s.format(s.default)}\``;
    const aliases = [...new Set([...s.urlAliases, ...s.flagAliases])];
    const values = s.choices.length > 0 ? s.choices.map((c) => `\`${c}\``).join(', ') : s.values;
    return `| \`${s.name}\` | \`${key}\` | ${values} | ${shown} | ${faces.join(', ')} | ${aliases.map((a) => `\`${a}\``).join(', ')} | ${s.doc} |`;
  });
  return [
    '| name | property | values | default | faces | older names | what it does |',
    '|---|---|---|---|---|---|---|',
    ...rows,
    '',
  ].join('\n');
}
