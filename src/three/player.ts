/**
 * A Quake 3 player as cgame assembles it: lower, upper on lower's `tag_torso`, head on upper's
 * `tag_head`, tags interpolated between frames like the engine, legs and torso on their own
 * animation timelines from animation.cfg, LOD models chosen by hand or by screen size.
 */
import { type AnimationClip, Box3, type Camera, LOD, Object3D, Sphere, Vector3 } from 'three';
import {
  ANIMATION_NAMES,
  type AnimationConfig,
  type AnimationName,
  frameForTime,
  parseAnimationCfg,
} from '../formats/animation-cfg.js';
import {
  type Catalogue,
  catalogue,
  PLAYER_PARTS,
  type PlayerModel,
  type PlayerPart,
} from '../formats/catalogue.js';
import { missingPartTags } from '../formats/content-check.js';
import {
  MD3ToonError,
  type MD3ToonErrorCategory,
  type MD3ToonErrorOptions,
  messageOf,
} from '../formats/error.js';
import { diagnoseLODs } from '../formats/md3/diagnostics.js';
import { parseMD3 } from '../formats/md3/read.js';
import type { MD3Model } from '../formats/md3/types.js';
import { parseSkin, type Skin } from '../formats/skin.js';
import type { VirtualFS } from '../formats/vfs.js';
import { barrelPath } from '../formats/weapon.js';
import { createAnimationClips } from './clips.js';
import type { ContentCache, ContentDiagnostic } from './content.js';
import { MD3Object, type MD3ObjectOptions, type MD3StyleOptions } from './md3-object.js';

/** Stable codes of {@link PlayerError}: match on these, not on messages. */
export type PlayerErrorCode =
  /** The content has no player of that name. */
  | 'NO_PLAYER'
  /** The player has no skin variant of that name. */
  | 'NO_SKIN'
  /** A LOD level asked for that not all three parts have. */
  | 'BAD_LOD';

/** A player that cannot be shown at all (one that loads with oddities gets diagnostics). */
export class PlayerError extends MD3ToonError<PlayerErrorCode> {
  /**
   * Each code's category. BAD_LOD is `parse`, the player's content lacking the level in one of
   * its parts (the `<md3-viewer>` element reports it as PARSE_ERROR).
   */
  static readonly categories: Readonly<Record<PlayerErrorCode, MD3ToonErrorCategory>> =
    Object.freeze({ NO_PLAYER: 'not-found', NO_SKIN: 'not-found', BAD_LOD: 'parse' });

  override readonly name = 'PlayerError';

  constructor(code: PlayerErrorCode, message: string, options: MD3ToonErrorOptions = {}) {
    super(code, PlayerError.categories[code], message, message, options);
  }
}

export interface PlayerOptions extends Omit<MD3ObjectOptions, 'look'> {
  /** Skin variant: `default`, `red`, `blue`, ... (default `default`). */
  skin?: string;
  /**
   * LOD level 0 (full detail), 1, 2, or `auto`: chosen each frame by the model's projected
   * size, as the engine's R_ComputeLOD with r_lodscale 5 (only levels all three parts have).
   */
  lod?: number | 'auto';
}

export const PLAYER_DEFAULTS = Object.freeze({ skin: 'default', lod: 0 as number | 'auto' });

/** The engine's default animations (CG_NewClientInfo: legs idle, torso stand). */
export const DEFAULT_LEGS: AnimationName = 'LEGS_IDLE';
export const DEFAULT_TORSO: AnimationName = 'TORSO_STAND';

/** r_lodscale's default. */
const LOD_SCALE = 5;

/**
 * One part's LOD models; three.js calls update(camera) before each render. Levels are switched
 * by the engine's rule: flod = (1 - projectedRadius * r_lodscale) * numLods, where projectedRadius
 * is the frame's bounding radius projected to normalised screen height.
 */
export class PartLOD extends LOD {
  readonly models: MD3Object[];
  /** Fixed level, or -1 for automatic. */
  fixed: number;
  readonly #world = new Vector3();
  readonly #view = new Vector3();
  readonly #scale = new Vector3();

  constructor(models: MD3Object[], level: number | 'auto') {
    super();
    this.models = models;
    this.fixed = level === 'auto' ? -1 : level;
    for (let i = 0; i < models.length; i++) this.addLevel(models[i], i);
    this.autoUpdate = true;
    this.#show(Math.max(this.fixed, 0));
  }

  /** The level shown. */
  get level(): number {
    return this.getCurrentLevel();
  }

  override update(camera: Camera): void {
    if (this.fixed >= 0) {
      this.#show(this.fixed);
      return;
    }
    const n = this.models.length;
    const base = this.models[0];
    const frame = base.model.frames[Math.min(Math.floor(base.frame), base.numFrames - 1)];
    this.getWorldPosition(this.#world);
    this.#view.copy(this.#world).applyMatrix4(camera.matrixWorldInverse);
    const dist = -this.#view.z;
    let flod = 0;
    if (dist > 0) {
      const scale = this.getWorldScale(this.#scale).x;
      const projected = Math.min(
        1,
        (camera.projectionMatrix.elements[5] * frame.radius * scale) / dist,
      );
      flod = 1 - projected * LOD_SCALE;
    }
    this.#show(Math.min(n - 1, Math.max(0, Math.trunc(flod * n))));
  }

  #show(level: number): void {
    for (let i = 0; i < this.levels.length; i++) this.levels[i].object.visible = i === level;
    (this as unknown as { _currentLevel: number })._currentLevel = level;
  }
}

/** A loaded player; see {@link loadPlayer}. */
export class MD3Player extends Object3D {
  readonly info: PlayerModel;
  readonly skin: string;
  readonly parts: Readonly<Record<PlayerPart, PartLOD>>;
  /** animation.cfg, or undefined when the player has none (frame 0 is shown). */
  readonly animationConfig: AnimationConfig | undefined;
  readonly diagnostics: readonly ContentDiagnostic[];
  /** Where upper sits: lower's tag_torso, posed each update. */
  readonly torsoMount = new Object3D();
  /** Where head sits: upper's tag_head. */
  readonly headMount = new Object3D();
  /** Upper's tag_weapon: attach a weapon here. */
  readonly weaponMount = new Object3D();
  /** The sphere the outline's depth falloff runs over: the whole player's, its weapon too. */
  readonly #depthSphere: Sphere;
  #legs: { name: AnimationName; start: number } = { name: DEFAULT_LEGS, start: 0 };
  #torso: { name: AnimationName; start: number } = { name: DEFAULT_TORSO, start: 0 };
  #time = 0;

  constructor(
    info: PlayerModel,
    skin: string,
    models: Record<PlayerPart, MD3Object[]>,
    animations: AnimationConfig | undefined,
    lod: number | 'auto',
    diagnostics: ContentDiagnostic[],
  ) {
    super();
    this.name = info.name;
    this.info = info;
    this.skin = skin;
    this.animationConfig = animations;
    this.diagnostics = diagnostics;
    const parts = {
      lower: new PartLOD(models.lower, lod),
      upper: new PartLOD(models.upper, lod),
      head: new PartLOD(models.head, lod),
    };
    this.parts = parts;
    for (const [name, part] of Object.entries(parts)) part.name = name;
    for (const mount of [this.torsoMount, this.headMount, this.weaponMount]) {
      mount.matrixAutoUpdate = false;
    }
    this.torsoMount.name = 'tag_torso';
    this.headMount.name = 'tag_head';
    this.weaponMount.name = 'tag_weapon';
    this.add(parts.lower, this.torsoMount);
    this.torsoMount.add(parts.upper, this.headMount, this.weaponMount);
    this.headMount.add(parts.head);
    this.update(0);
    // The outline's depth falloff runs over the whole player, not each part.
    this.updateMatrixWorld(true);
    const sphere = new Box3().setFromObject(this).getBoundingSphere(new Sphere());
    this.#depthSphere = sphere;
    for (const model of [...models.lower, ...models.upper, ...models.head]) {
      model.setOutlineDepthBounds({ object: this, sphere });
    }
  }

  /** The animation on the legs and on the torso. */
  get legsAnimation(): AnimationName {
    return this.#legs.name;
  }

  get torsoAnimation(): AnimationName {
    return this.#torso.name;
  }

  /**
   * Starts an animation at `time` (ms, default the last update's): LEGS_ ones on the legs,
   * TORSO_ ones on the torso, BOTH_ ones on both, as cgame's legsAnim and torsoAnim. Without
   * an animation.cfg the player keeps showing frame 0.
   *
   * @throws RangeError for a name that is no animation of the player's animation.cfg.
   */
  play(name: AnimationName, time = this.#time): void {
    if (
      !ANIMATION_NAMES.includes(name) ||
      (this.animationConfig && !this.animationConfig.byName[name])
    ) {
      const cfg = this.animationConfig;
      const has = cfg
        ? `it has ${cfg.animations.map((a) => a.name).join(', ')}`
        : 'it has no animation.cfg';
      throw new RangeError(`player ${this.info.name} has no animation "${name}": ${has}`);
    }
    if (name.startsWith('LEGS_') || name.startsWith('BOTH_')) this.#legs = { name, start: time };
    if (name.startsWith('TORSO_') || name.startsWith('BOTH_')) this.#torso = { name, start: time };
    this.update(time);
  }

  /**
   * Poses the player at `time` (ms): each timeline's frame by CG_RunLerpFrame's rule
   * (frameForTime), tags blended between the frames. Without animation.cfg, frame 0.
   */
  update(time: number): void {
    this.#time = time;
    const cfg = this.animationConfig;
    const pose = (part: PartLOD, timeline: { name: AnimationName; start: number }) => {
      let frame = 0;
      let next = 0;
      let t = 0;
      if (cfg) {
        const p = frameForTime(cfg.byName[timeline.name], time - timeline.start);
        frame = p.frame;
        next = p.nextFrame;
        t = p.t;
      }
      for (const model of part.models) model.setFrame(frame, next, t);
    };
    pose(this.parts.lower, this.#legs);
    pose(this.parts.upper, this.#torso);
    this.#mountTags();
  }

  /**
   * Holds the legs and the torso at one frame of their own files (a fraction blends towards the
   * next frame), whatever the animations; the tags follow. {@link update} animates again.
   */
  setFrame(frame: number): void {
    for (const part of [this.parts.lower, this.parts.upper]) {
      for (const model of part.models) model.frame = Math.min(frame, model.numFrames - 1);
    }
    this.#mountTags();
  }

  #mountTags(): void {
    const lower = this.parts.lower.models[0];
    const upper = this.parts.upper.models[0];
    mount(this.torsoMount, lower, 'tag_torso');
    mount(this.headMount, upper, 'tag_head');
    mount(this.weaponMount, upper, 'tag_weapon');
  }

  /**
   * Places `object` on a tag of the player (default tag_weapon, in the hand); its models'
   * outlines thin with depth over the player's sphere, as the player's own do.
   */
  attachToTag(object: Object3D, tag: 'tag_weapon' | 'tag_head' | 'tag_torso' = 'tag_weapon'): void {
    const mounts = {
      tag_weapon: this.weaponMount,
      tag_head: this.headMount,
      tag_torso: this.torsoMount,
    };
    mounts[tag].add(object);
    object.traverse((o) => {
      if (o instanceof MD3Object)
        o.setOutlineDepthBounds({ object: this, sphere: this.#depthSphere });
    });
  }

  /** The animations as three.js clips for AnimationMixer, per part (see createAnimationClips). */
  clips(part: 'lower' | 'upper'): AnimationClip[] {
    if (!this.animationConfig) return [];
    return createAnimationClips(this.animationConfig, part, this.parts[part].models[0].numFrames);
  }

  /**
   * Switches every part (every LOD level, and what is attached to its tags) to another style
   * without reloading: see {@link MD3Object.setStyle}.
   */
  setStyle(style: 'cel' | 'sketch', options: MD3StyleOptions = {}): void {
    this.traverse((o) => {
      if (o instanceof MD3Object) o.setStyle(style, options);
    });
  }

  /** Every part's LOD level 0 MD3Object, for AnimationMixer targets and inspection. */
  get lower(): MD3Object {
    return this.parts.lower.models[0];
  }

  get upper(): MD3Object {
    return this.parts.upper.models[0];
  }

  get head(): MD3Object {
    return this.parts.head.models[0];
  }

  override dispose(): void {
    for (const part of PLAYER_PARTS) for (const m of this.parts[part].models) m.dispose();
  }
}

/** Copies the pose of a model's tag (already interpolated by setFrame) onto a mount. */
function mount(target: Object3D, model: MD3Object, tag: string): void {
  const source = model.tags.get(tag);
  if (source) target.matrix.copy(source.matrix);
  else target.matrix.identity();
  target.matrixWorldNeedsUpdate = true;
}

/**
 * Finds a player by name (`sarge`) or folder (`models/players/sarge/`, any case, any slash), in
 * a VFS or in a catalogue made already.
 */
export function findPlayer(source: VirtualFS | Catalogue, which: string): PlayerModel {
  const name = which.replace(/\\/g, '/').replace(/\/+$/, '').split('/').pop()!.toLowerCase();
  const { players } = 'players' in source ? source : catalogue(source);
  const player = players.find((p) => p.name === name);
  if (!player) {
    throw new PlayerError(
      'NO_PLAYER',
      `no player "${which}": ${players.length ? `the content has ${players.map((p) => p.name).join(', ')}` : 'the content has no players (models/players/NAME/ with lower, upper and head.md3)'}`,
    );
  }
  return player;
}

/**
 * Loads a player from content: its three parts (and their LOD models when asked for), the skin
 * variant's textures found as the engine finds them, and animation.cfg. Reads only that
 * player's files and the shader scripts from the VirtualFS.
 *
 * Oddities (a surface without a texture, a LOD whose tags or frames differ, no animation.cfg)
 * are diagnostics on the player, never failures; a missing player or skin variant is a
 * PlayerError, a broken MD3 its MD3Error (named by file).
 *
 * @example
 * const vfs = new VirtualFS(); vfs.addPK3(bytes, 'pak2-players.pk3');
 * const sergei = await loadPlayer(new ContentCache(vfs), 'sergei', { skin: 'blue' });
 * sergei.play('LEGS_RUN'); sergei.update(performance.now());
 */
export async function loadPlayer(
  shared: ContentCache,
  which: string | PlayerModel,
  options: PlayerOptions = {},
): Promise<MD3Player> {
  // One load: what it inflates is counted on its own (ContentBudget.forLoad).
  const content = shared.forLoad();
  const vfs = content.vfs;
  const info = typeof which === 'string' ? findPlayer(content.catalogue(), which) : which;
  const skinName = (options.skin ?? PLAYER_DEFAULTS.skin).toLowerCase();
  const diagnostics: ContentDiagnostic[] = [];
  let variant = info.skins.find((s) => s.name === skinName);
  if (!variant) {
    if (info.skins.length > 0) {
      throw new PlayerError(
        'NO_SKIN',
        `player ${info.name} has no skin "${skinName}": it has ${info.skins.map((s) => s.name).join(', ')}`,
      );
    }
    // No .skin at all (a pack with the models only): drawn with the models' own shaders, as the
    // renderer draws a model given no skin. The game itself would not show this player.
    variant = { name: skinName, files: {}, complete: false, icon: undefined };
    diagnostics.push({
      code: 'NO_SKIN_FILES',
      where: info.folder,
      message: `${info.folder}: no .skin files: drawn with the models' own shaders; the game refuses this player (cgame falls back to its default model)`,
    });
  }
  const lod = options.lod ?? PLAYER_DEFAULTS.lod;
  const levels = lod === 'auto' ? [0, ...info.lodLevels] : [lod];
  for (const level of levels) {
    if (level !== 0 && !info.lodLevels.includes(level)) {
      throw new PlayerError(
        'BAD_LOD',
        `player ${info.name} has no LOD ${level} for all three parts (has 0${info.lodLevels.map((l) => `, ${l}`).join('')})`,
      );
    }
  }

  const readModel = async (path: string): Promise<MD3Model> => {
    const model = parseMD3(await vfs.read(path), {
      file: path,
      largeModels: vfs.budget.limits.largeModels,
    });
    model.name ||= path;
    return model;
  };
  const readSkin = async (part: PlayerPart): Promise<Skin | undefined> => {
    const path = variant.files[part];
    if (!path && info.skins.length === 0) return undefined;
    if (!path) {
      diagnostics.push({
        code: 'MISSING_SKIN',
        where: info.folder,
        message: `${info.folder}: no ${part}_${skinName}.skin; ${part} uses its own shaders`,
      });
      return undefined;
    }
    try {
      return parseSkin(await vfs.readText(path), path);
    } catch (error) {
      diagnostics.push({ code: 'BAD_SKIN', where: path, message: messageOf(error) });
      return undefined;
    }
  };
  const readAnimations = async (): Promise<AnimationConfig | undefined> => {
    const path = info.animationCfg;
    if (!path) {
      diagnostics.push({
        code: 'NO_ANIMATION_CFG',
        where: info.folder,
        message: `${info.folder}: no animation.cfg; the player stands at frame 0`,
      });
      return undefined;
    }
    try {
      return parseAnimationCfg(await vfs.readText(path), path);
    } catch (error) {
      diagnostics.push({ code: 'BAD_ANIMATION_CFG', where: path, message: messageOf(error) });
      return undefined;
    }
  };

  const partFiles = (part: PlayerPart, wanted: number[]) =>
    wanted.map((level) =>
      level === 0
        ? info.parts[part].path
        : info.parts[part].path.replace(/\.md3$/, `_${level}.md3`),
    );
  // A LOD model that does not load costs its level only (a diagnostic); level 0 must load.
  const readLevel = async (path: string, level: number): Promise<MD3Model | undefined> => {
    try {
      return await readModel(path);
    } catch (error) {
      if (level === 0 || !(error instanceof MD3ToonError)) throw error;
      diagnostics.push({
        code: 'BAD_LOD',
        where: path,
        message: `${messageOf(error)}; LOD ${level} is left out`,
      });
      return undefined;
    }
  };
  const readParts = (wanted: number[]) =>
    Promise.all(
      PLAYER_PARTS.map(async (part) => {
        const files = partFiles(part, wanted);
        const [skin, models] = await Promise.all([
          readSkin(part),
          Promise.all(files.map((f, i) => readLevel(f, wanted[i]))),
        ]);
        return { part, files, skin, models };
      }),
    );
  // From an archive read by ranges: the parts, their skins and animation.cfg in a request or
  // two (they lie together), not one each after the other.
  const ahead = PLAYER_PARTS.flatMap((part) => [...partFiles(part, levels), variant.files[part]]);
  await vfs.prefetch([...ahead, info.animationCfg].filter((p) => p !== undefined));
  const [animations, read] = await Promise.all([readAnimations(), readParts(levels)]);
  let shownLod = lod;
  const kept = levels.flatMap((_, i) => (read.every((p) => p.models[i]) ? [i] : []));
  let shownLevels = kept.map((i) => levels[i]);
  let parts = read.map(({ part, files, skin, models }) => ({
    part,
    skin,
    files: kept.map((i) => files[i]),
    models: kept.map((i) => models[i] as MD3Model),
  }));
  if (kept.length === 0) {
    // The one level asked for is broken: the player at level 0, as the engine falls back.
    shownLod = 0;
    shownLevels = [0];
    parts = (await readParts([0])).map((p) => ({ ...p, models: p.models as MD3Model[] }));
  }

  const objects = {} as Record<PlayerPart, MD3Object[]>;
  // And their images, together.
  const images = await Promise.all(
    parts.flatMap(({ skin, models }) => models.map((m) => content.imagePaths(m.surfaces, skin))),
  );
  await vfs.prefetch(images.flat());
  // Every part's images asked for at once (read by ranges: requests in flight together);
  // what each noticed said in the parts' order, as read one after another.
  const looks = await Promise.all(
    parts.map(({ skin, files, models }) =>
      Promise.all(
        models.map(async (model, i) => {
          const noticed: ContentDiagnostic[] = [];
          const found = await content.looks(model.surfaces, skin, files[i], noticed);
          return { found, noticed };
        }),
      ),
    ),
  );
  for (const [k, { part, files, models }] of parts.entries()) {
    checkParts(part, files, models, diagnostics);
    objects[part] = models.map((model, i) => {
      const { found, noticed } = looks[k][i];
      diagnostics.push(...noticed);
      const object = new MD3Object(model, { ...options, look: (s) => found.get(s.name) });
      object.own(content.holding(found));
      object.name = `${info.name} ${part}${shownLevels[i] ? `_${shownLevels[i]}` : ''}`;
      return object;
    });
  }
  return new MD3Player(info, skinName, objects, animations, shownLod, diagnostics);
}

/** LOD models whose frames or tags differ from the base model's, and missing attachment tags. */
function checkParts(
  part: PlayerPart,
  files: string[],
  models: MD3Model[],
  diagnostics: ContentDiagnostic[],
): void {
  diagnostics.push(...missingPartTags(part, files, models));
  if (models.length > 1) {
    for (const d of diagnoseLODs(models[0], models.slice(1))) {
      diagnostics.push({ code: 'BAD_LOD', where: files[0], message: `${files[0]}: ${d.message}` });
    }
  }
}

/** An MD3 that is not a player part, with what its loading noticed. */
export interface LoadedModel {
  object: MD3Object;
  diagnostics: ContentDiagnostic[];
}

/**
 * Loads any MD3 of the content (a weapon, an item, a map object) with its own shaders, as the
 * engine draws a model without a skin; attach a weapon with `player.attachToTag(object)`.
 *
 * @example
 * const { object } = await loadModel(content, 'models/weapons2/machinegun/machinegun.md3');
 * player.attachToTag(object, 'tag_weapon');
 */
export async function loadModel(
  shared: ContentCache,
  path: string,
  options: Omit<MD3ObjectOptions, 'look'> = {},
): Promise<LoadedModel> {
  const content = shared.forLoad();
  const diagnostics: ContentDiagnostic[] = [];
  const model = parseMD3(await content.vfs.read(path), {
    file: path,
    largeModels: content.vfs.budget.limits.largeModels,
  });
  const looks = await content.looks(model.surfaces, undefined, path, diagnostics);
  const object = new MD3Object(model, { ...options, look: (s) => looks.get(s.name) });
  object.own(content.holding(looks));
  object.name = path;
  return { object, diagnostics };
}

/** A weapon as a player holds it; see {@link loadWeapon}. */
export interface LoadedWeapon extends LoadedModel {
  /** Its `NAME_barrel.md3`, on its `tag_barrel`, when the content has one. */
  barrel?: MD3Object;
}

/**
 * Loads a weapon model of the content as cgame builds it for a player (CG_AddPlayerWeapon):
 * the weapon itself and, when the content has its `NAME_barrel.md3`, the barrel on the
 * weapon's `tag_barrel` (at the weapon's origin, with a diagnostic, when it has no such tag; a
 * barrel that does not load is a diagnostic too). Hold it with {@link MD3Player.attachToTag}
 * (`tag_weapon`): it then follows the torso's animation.
 *
 * @throws what {@link loadModel} throws for the weapon itself (a missing file, a broken MD3)
 */
export async function loadWeapon(
  content: ContentCache,
  path: string,
  options: Omit<MD3ObjectOptions, 'look'> = {},
): Promise<LoadedWeapon> {
  const weapon = await loadModel(content, path, options);
  const barrelFile = barrelPath(path);
  if (!content.vfs.has(barrelFile)) return weapon;
  try {
    const barrel = await loadModel(content, barrelFile, options);
    weapon.diagnostics.push(...barrel.diagnostics);
    const tag = weapon.object.tags.get('tag_barrel');
    if (!tag) {
      weapon.diagnostics.push({
        code: 'MISSING_TAG',
        where: path,
        message: `${path}: no tag_barrel; its barrel stays at the weapon's origin`,
      });
    }
    (tag ?? weapon.object).add(barrel.object);
    return { ...weapon, barrel: barrel.object };
  } catch (error) {
    if (!(error instanceof MD3ToonError)) throw error;
    weapon.diagnostics.push({ code: 'BAD_WEAPON', where: barrelFile, message: messageOf(error) });
    return weapon;
  }
}
