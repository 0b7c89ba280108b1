/** Engine-wide constants and string rules shared by the Quake 3 formats. */

/** ioquake3's MAX_QPATH (q_shared.h): names live in arrays of this many bytes, NUL included. */
export const MAX_QPATH = 64;

/** ASCII-only lowercasing, as C's tolower in the engine's "C" locale (Q_strlwr, Q_stricmp). */
export function asciiLower(s: string): string {
  return s.replace(/[A-Z]+/g, (m) => m.toLowerCase());
}
