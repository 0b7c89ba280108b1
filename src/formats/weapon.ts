/**
 * Where Quake 3 keeps a weapon's models (cgame's CG_RegisterWeapon): `NAME.md3` in
 * `models/weapons2/NAME/`, its barrel `NAME_barrel.md3` beside it. Pure: paths only.
 */

/** The folder of the game's weapon models. */
export const WEAPONS_FOLDER = 'models/weapons2/';

/** A weapon's model by its short name: `machinegun` is `models/weapons2/machinegun/machinegun.md3`. */
export function weaponPath(name: string): string {
  return `${WEAPONS_FOLDER}${name}/${name}.md3`;
}

/** Where the game looks for a weapon's barrel: `NAME_barrel.md3` beside `NAME.md3`. */
export function barrelPath(path: string): string {
  return path.replace(/(\.md3)?$/i, '_barrel.md3');
}
