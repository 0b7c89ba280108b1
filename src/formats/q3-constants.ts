/** ioquake3's MAX_QPATH (q_shared.h): names live in arrays of this many bytes, NUL included. */
export const MAX_QPATH = 64;
