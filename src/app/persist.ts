/**
 * The page's settings between visits: read from the URL query, then the hash (a shared link),
 * else the last visit's (localStorage); written back to the hash and localStorage on each change,
 * so that a link reproduces the view and a visit resumes the last one.
 */
import { parseSettings, type Settings, serializeSettings } from '../view/settings.js';

const STORAGE_KEY = 'md3-toon settings';

/** The settings to start with. Invalid values warn and keep their defaults. */
export function initialSettings(): Settings {
  const query = new URLSearchParams(window.location.search);
  const hash = new URLSearchParams(window.location.hash.slice(1));
  const stored = hash.size === 0 && query.size === 0 ? localStorage.getItem(STORAGE_KEY) : null;
  const merged = new URLSearchParams(stored ?? '');
  for (const [k, v] of query) merged.set(k, v);
  for (const [k, v] of hash) merged.set(k, v);
  return parseSettings(merged);
}

/** Puts the settings in the hash and localStorage (not the one-shot ones of md3-toon render). */
export function remember(settings: Settings): void {
  const text = serializeSettings(settings);
  history.replaceState(
    null,
    '',
    `${window.location.pathname}${window.location.search}${text ? `#${text}` : ''}`,
  );
  try {
    localStorage.setItem(STORAGE_KEY, text);
  } catch {
    // Private windows may refuse storage: the hash still holds the settings.
  }
}
