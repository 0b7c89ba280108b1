/**
 * A scene and its camera for one view, without a renderer: what is shown (one .md3, or a player
 * or model from Quake 3 content, such as the bundled sample's player folder), rebuilt from the settings whenever they
 * change, animated each frame. Loading something new replaces what was shown only once it has
 * loaded: a file that fails leaves the previous model on screen. The page's Viewer draws one
 * with its own renderer; every `<md3-viewer>` element has one, drawn by the shared renderer.
 */
import {
  Box3,
  type DataArrayTexture,
  Mesh,
  type Object3D,
  PerspectiveCamera,
  Scene,
  Vector3,
  type WebGLRenderer,
} from 'three';
import type { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';
import type { AnimationName } from '../formats/animation.js';
import { type Catalogue, defaultPick } from '../formats/catalogue.js';
import { messageOf } from '../formats/error.js';
import type { MD3Model } from '../formats/md3/types.js';
import type { ContentCache, ContentDiagnostic } from '../three/content.js';
import { MD3Object, type MD3ObjectOptions } from '../three/md3-object.js';
import type { OutlineSVG } from '../three/outline-svg.js';
import { loadModel, loadPlayer, loadWeapon, type MD3Player } from '../three/player.js';
import { loadSketch, sketchParts } from '../three/sketch-link.js';
import { defaultDistance, fitDistance, type ViewAngles, viewDirection } from './framing.js';
import { SETTING_DEFAULTS, type Settings } from './settings.js';

/** What the viewer shows, before it is built into three.js objects. */
export type Source =
  | { kind: 'model'; model: MD3Model; label: string }
  | {
      kind: 'content';
      content: ContentCache;
      label: string;
      player?: string;
      model?: string;
      /**
       * Called instead of `content.dispose()` when the stage is done with the content (content
       * shared with other stages: the owner frees it when the last one lets go).
       */
      release?: () => void;
      /**
       * Settings this content asks for where the user left the default (the bundled sample
       * walks and waves): see {@link Stage.settings}.
       */
      settings?: Partial<Settings>;
    };

/** What is on screen, built from a source and the settings. */
interface Shown {
  root: Object3D;
  objects: MD3Object[];
  player?: MD3Player;
  weapon?: MD3Object;
  diagnostics: ContentDiagnostic[];
  label: string;
  /** The settings it was built with that a restyle cannot change (see {@link buildKey}). */
  key: string;
}

/**
 * What only a new build can change: the geometry's normals, the outline's edges, the skin, the
 * LOD, the animations started and the weapon held. Settings outside it (mode, tones, light,
 * strokes) restyle what is shown in place.
 */
function buildKey(p: Settings, options: Omit<MD3ObjectOptions, 'look'>): string {
  const { outline, normals } = options;
  return JSON.stringify([
    outline,
    normals,
    p.skin,
    p.lod,
    p.legsAnimation,
    p.torsoAnimation,
    p.weapon,
  ]);
}

/** What a content source picks, as `player:NAME` or `model:PATH`; undefined for its default. */
function pickOf(source: Extract<Source, { kind: 'content' }>): string | undefined {
  if (source.model !== undefined) return `model:${source.model}`;
  return source.player !== undefined ? `player:${source.player}` : undefined;
}

/** A content source's textures freed, or handed back to whoever shares it. */
function releaseContent(source: Extract<Source, { kind: 'content' }>): void {
  if (source.release) source.release();
  else void source.content.dispose();
}

/** Frees a weapon and what sits on its tags (its barrel). */
function disposeWeapon(weapon: MD3Object): void {
  weapon.removeFromParent();
  weapon.traverse((o) => {
    if (o instanceof MD3Object) o.dispose();
  });
}

/** A neutral colour for a bare model's surfaces (no skin, so no textures to look for). */
const BARE_COLOR: [number, number, number] = [0.72, 0.75, 0.82];

export class Stage {
  readonly scene = new Scene();
  readonly camera = new PerspectiveCamera(40, 1, 1, 1000);
  /** Orbit controls that follow the framing (their target is set by {@link frame}). */
  controls: OrbitControls | undefined;
  /** What the camera looks at, from the last {@link frame}. */
  readonly target = new Vector3();
  /** The camera's distance from {@link target} chosen by the last {@link frame}. */
  framedDistance = 100;
  /** The settings as given (the page's URL, the element's attributes). */
  params: Settings;
  source: Source | undefined;
  shown: Shown | undefined;
  /** Animation time in ms, advanced by `speed` while playing. */
  time = 0;
  playing = true;
  speed = 1;
  /** Step between frames instead of blending them. */
  interpolate = true;
  /**
   * Debug views: triangle edges, the tags' axes, the bounding box (those two drawn by a
   * subclass's {@link debugHelpers}: the page's Viewer).
   */
  readonly debug = { wireframe: false, tags: false, bounds: false };
  /** The debug helpers {@link debugHelpers} made for what is shown. */
  #helpers: Object3D[] = [];
  #strokes: DataArrayTexture | undefined;
  #strokesBuckets = 0;
  #last = performance.now();

  constructor(params: Settings) {
    this.params = params;
    this.camera.position.set(60, 20, 90);
  }

  /**
   * The settings what is shown is drawn with: {@link params}, where the source's own settings
   * fill in those left at their defaults.
   */
  settings(source: Source | undefined = this.source): Settings {
    const own = source?.kind === 'content' ? source.settings : undefined;
    if (!own) return this.params;
    const out = { ...this.params };
    for (const [key, value] of Object.entries(own) as [keyof Settings, unknown][]) {
      if (JSON.stringify(this.params[key]) === JSON.stringify(SETTING_DEFAULTS[key])) {
        (out as Record<keyof Settings, unknown>)[key] = value;
      }
    }
    return out;
  }

  /** MD3Object's options for the settings. */
  objectOptions(p: Settings = this.settings()): Omit<MD3ObjectOptions, 'look'> {
    const sketch = p.mode === 'sketch';
    if (sketch && (!this.#strokes || this.#strokesBuckets < p.buckets)) {
      this.#strokes?.dispose();
      this.#strokes = sketchParts().createDefaultSketchTexture({ buckets: p.buckets });
      this.#strokesBuckets = p.buckets;
    }
    return {
      style: sketch ? 'sketch' : 'cel',
      // Plain: one tone (no darkening), texture colours; normals: the debug view.
      ramp: {
        tones: p.tones,
        ...(p.thresholds && !sketch ? { thresholds: p.thresholds } : {}),
        shadingFactor: p.mode === 'plain' ? 1 : p.shadingFactor,
      },
      ...(p.mode === 'normals' ? { debugNormals: true } : {}),
      ...(sketch
        ? {
            sketch: {
              buckets: p.buckets,
              ...(p.thresholds ? { thresholds: p.thresholds } : {}),
              method: p.sketchMethod,
              mapping: p.mapping,
              scale: p.strokeScale,
              blend: p.blend,
              debugBuckets: p.debug === 'buckets',
              ...(this.#strokes ? { strokes: this.#strokes } : {}),
            },
          }
        : {}),
      colorMode: p.mode === 'plain' ? 'texture' : p.color,
      light: {
        lightDirection: new Vector3(...p.light),
        lightSpace: p.lightSpace,
        perFragment: p.shade === 'fragment' || p.mode === 'normals',
      },
      outline: {
        mode: p.outline,
        width: p.outlineWidth,
        color: p.outlineColor,
        creaseAngle: p.crease,
        ...(p.outlineEdges === 'auto' ? {} : { edges: p.outlineEdges }),
        depthRatio: p.outlineDepthRatio,
        lengthTaper: p.outlineLengthTaper,
        colorFrom: p.outlineColorFrom,
        rampFactor: p.outlineRampFactor,
        style: p.outlineStyle,
        seed: p.outlineSeed,
      },
      normals: p.normals,
    };
  }

  /** The user's own stroke texture (sketch mode), used until the bucket count changes. */
  setStrokes(texture: DataArrayTexture, buckets: number): void {
    if (this.#strokes && this.#strokes !== texture) this.#strokes.dispose();
    this.#strokes = texture;
    this.#strokesBuckets = buckets;
  }

  /** Back to the generated pencil strokes (made at the next build that needs them). */
  clearStrokes(): void {
    this.#strokes?.dispose();
    this.#strokes = undefined;
    this.#strokesBuckets = 0;
  }

  /** What the current content holds (players, skins, models), for the catalogue. */
  catalogue(): Catalogue | undefined {
    return this.source?.kind === 'content' ? this.source.content.catalogue() : undefined;
  }

  /**
   * Shows `source` with the current settings; replaces what is shown only when it has built.
   * @throws whatever loading threw (the caller shows it; the previous model stays).
   */
  async show(source: Source, frame = true): Promise<void> {
    const next = (await this.#takePrepared(source)) ?? (await this.#build(source));
    const previous = this.source;
    this.source = source;
    this.#swap(next);
    // Content opened before (its textures) goes with what showed it.
    // (Shared content is handed back once per source shown: its owner counts them.)
    if (previous?.kind === 'content' && previous !== source) {
      if (previous.release) previous.release();
      else if (source.kind !== 'content' || source.content !== previous.content) {
        void previous.content.dispose();
      }
    }
    if (frame) this.reframe();
  }

  /**
   * Shows what is shown with new settings (a failure keeps the old build): in place when only
   * its materials change (mode, cel or sketch, tones, strokes, light: {@link restyle}), else
   * built again from the source.
   */
  async rebuild(): Promise<void> {
    if (!this.source) return;
    if (this.settings().mode === 'sketch') await loadSketch();
    if (this.restyle()) return;
    this.#swap(await this.#build(this.source));
  }

  /**
   * Rebuilds the materials of what is shown for the current settings, keeping the loaded
   * objects (MD3Object.setStyle): cel and sketch switch without reloading.
   *
   * @returns false, changing nothing, when the settings need a new build (another skin, LOD,
   * outline or normals).
   */
  restyle(): boolean {
    const shown = this.shown;
    if (!shown) return false;
    const p = this.settings();
    const options = this.objectOptions(p);
    if (buildKey(p, options) !== shown.key) return false;
    const { style, ramp, colorMode, light, debugNormals, sketch, scene } = options;
    const styleOptions = { ramp, colorMode, light, debugNormals: debugNormals ?? false };
    const extra = { ...(sketch ? { sketch } : {}), ...(scene ? { scene } : {}) };
    const targets = shown.player ? [shown.player] : shown.objects;
    for (const o of targets) o.setStyle(style ?? 'cel', { ...styleOptions, ...extra });
    this.applyDebug();
    return true;
  }

  /** The builds {@link prepare} started, in the order asked, for the shows that ask for them. */
  #prepared: Prepared[] = [];

  /**
   * Starts building other players or models of a content, without showing them: each of
   * `picks` is a source with settings over the stage's, and the next {@link show} of one of them
   * with those settings takes its build instead of starting one. The builds run one after
   * another in the order given (the first is the one needed first); one already prepared for the
   * same pick and settings is kept, and the others not asked for again are freed. A batch of
   * pictures asks for the next two while the GPU draws one, so that there is always one being
   * built. A build not taken is freed by a later prepare, by a show of none of them, or by
   * {@link dispose}; one that fails is built again by its show, which says why.
   */
  prepare(
    ...picks: { source: Extract<Source, { kind: 'content' }>; settings?: Partial<Settings> }[]
  ): void {
    const wanted: Prepared[] = [];
    const kept = new Set<Prepared>();
    for (const { source, settings = {} } of picks) {
      const pick = pickOf(source);
      if (pick === undefined) continue;
      const p = { ...this.settings(source), ...settings };
      const key = buildKey(p, this.objectOptions(p));
      const same = this.#prepared.find(
        (b) => b.content === source.content && b.pick === pick && b.key === key && !kept.has(b),
      );
      if (same) {
        kept.add(same);
        wanted.push(same);
        continue;
      }
      // After the builds asked for before it (the one shown first is not slowed by the ones
      // after it); never after a build being freed, which no show waits for.
      const before = wanted.at(-1)?.build;
      const build = (before ?? Promise.resolve())
        .catch(() => undefined)
        .then(() => this.#build(source, p));
      build.catch(() => {});
      wanted.push({ content: source.content, pick, key, build });
    }
    for (const b of this.#prepared) if (!kept.has(b)) dropBuild(b);
    this.#prepared = wanted;
  }

  /**
   * The prepared build of what `source` picks with the settings now, or undefined: then every
   * prepared build is freed (a show of something else).
   */
  async #takePrepared(source: Source): Promise<Shown | undefined> {
    // Nothing prepared: no build key either (sketch mode's needs its module loaded first).
    if (this.#prepared.length === 0) return undefined;
    const p = this.settings(source);
    const key = buildKey(p, this.objectOptions(p));
    const at =
      source.kind === 'content'
        ? this.#prepared.findIndex(
            (b) => b.content === source.content && b.pick === pickOf(source) && b.key === key,
          )
        : -1;
    if (at < 0) {
      this.#dropPrepared();
      return undefined;
    }
    const [taken] = this.#prepared.splice(at, 1);
    const built = await taken.build.catch(() => undefined);
    // An image it could not have is tried again by a build of its own, the other prepared builds
    // let go of first: the texture budget may have had no room for it beside what was shown and
    // prepared then (a single picture of the pick would have it); a bad file says so again.
    if (built?.diagnostics.some((d) => d.code === 'BAD_IMAGE')) {
      disposeShown(built);
      this.#dropPrepared();
      return undefined;
    }
    return built;
  }

  #dropPrepared(): void {
    for (const b of this.#prepared) dropBuild(b);
    this.#prepared = [];
  }

  /** Builds replaced but not yet freed (see {@link afterDraw}). */
  readonly #retired: Shown[] = [];

  #swap(next: Shown): void {
    this.#removeShown();
    this.shown = next;
    this.scene.add(next.root);
    this.update(0);
    this.applyDebug();
  }

  /** Moves the light without rebuilding: every material's lightDirection uniform. */
  setLight(light: [number, number, number]): void {
    this.params.light = light;
    const direction = new Vector3(...light).normalize();
    this.shown?.root.traverse((o) => {
      if (!(o instanceof Mesh)) return;
      for (const m of Array.isArray(o.material) ? o.material : [o.material]) {
        const uniform = (m as { uniforms?: Record<string, { value: unknown }> }).uniforms
          ?.lightDirection;
        if (uniform?.value instanceof Vector3) uniform.value.copy(direction);
      }
    });
  }

  /**
   * The helpers of the debug views `debug.tags` and `debug.bounds` for `root`, each already
   * added to the scene or the model; removed and disposed by the stage. None here: the page's
   * Viewer draws them, so that an element's module carries no helper classes.
   */
  protected debugHelpers(_root: Object3D): Object3D[] {
    return [];
  }

  /** Shows or hides the debug views for what is shown. */
  applyDebug(): void {
    this.#removeHelpers();
    const root = this.shown?.root;
    if (!root) return;
    root.traverse((o) => {
      if (o instanceof Mesh) {
        for (const m of Array.isArray(o.material) ? o.material : [o.material]) {
          if ('wireframe' in m) m.wireframe = this.debug.wireframe;
        }
      }
    });
    this.#helpers = this.debugHelpers(root);
  }

  async #build(source: Source, p = this.settings(source)): Promise<Shown> {
    // Sketch mode's code and its CPU cut's WebAssembly kernel are chunks of their own in the
    // standalone module: loaded first, so that the surfaces built use them (the kernel resolves
    // false where it cannot run, and they cut in JavaScript).
    if (p.mode === 'sketch') await loadSketch();
    const options = this.objectOptions(p);
    const key = buildKey(p, options);
    if (source.kind === 'model') {
      const object = new MD3Object(source.model, { ...options, fallbackColor: BARE_COLOR });
      return { root: object, objects: [object], diagnostics: [], label: source.label, key };
    }
    const pick =
      source.model !== undefined
        ? { model: source.model }
        : source.player !== undefined
          ? { player: source.player }
          : defaultPick(source.content.catalogue());
    if (pick === undefined) throw new Error(`${source.label}: no MD3 models in it`);
    if ('model' in pick) {
      const { object, diagnostics } = await loadModel(source.content, pick.model, options);
      return { root: object, objects: [object], diagnostics, label: pick.model, key };
    }
    const which = pick.player;
    const player = await loadPlayer(source.content, which, {
      ...options,
      skin: p.skin,
      lod: p.lod,
    });
    for (const name of [p.legsAnimation, p.torsoAnimation]) {
      if (name === undefined) continue;
      try {
        player.play(name as AnimationName, 0);
      } catch (error) {
        console.warn(`md3-toon: ${name} ignored: ${messageOf(error)}`);
      }
    }
    const diagnostics = [...player.diagnostics];
    const weapon = p.weapon
      ? await this.#holdWeapon(source.content, player, p.weapon, options)
      : undefined;
    if (weapon) diagnostics.push(...weapon.diagnostics);
    return {
      root: player,
      objects: [],
      player,
      ...(weapon?.object ? { weapon: weapon.object } : {}),
      diagnostics,
      label: `${player.name} (${player.skin})`,
      key,
    };
  }

  /**
   * The `weapon` setting's model (and barrel) in the player's hand; one that does not load is
   * a diagnostic, the player shown without it (as a bad setting never breaks the view).
   */
  async #holdWeapon(
    content: ContentCache,
    player: MD3Player,
    path: string,
    options: Omit<MD3ObjectOptions, 'look'>,
  ): Promise<{ object?: MD3Object; diagnostics: ContentDiagnostic[] }> {
    try {
      const weapon = await loadWeapon(content, path, options);
      player.attachToTag(weapon.object, 'tag_weapon');
      return weapon;
    } catch (error) {
      return {
        diagnostics: [
          { code: 'BAD_WEAPON', where: path, message: `weapon ${path}: ${messageOf(error)}` },
        ],
      };
    }
  }

  /** With interpolation off: the frame shown whole, not blended towards the next. */
  readonly #snap = (o: MD3Object): void => {
    if (!this.interpolate) o.setFrame(Math.floor(o.frame), Math.floor(o.frame), 0);
  };

  /** Poses what is shown at the viewer's time (or the settings' fixed frame or time). */
  update(now: number): void {
    const dt = Math.min(100, Math.max(0, now - this.#last));
    this.#last = now;
    if (this.playing) this.time += dt * this.speed;
    const shown = this.shown;
    if (!shown) return;
    const p = this.params;
    const snap = this.#snap;
    if (shown.player) {
      if (p.frame !== undefined) shown.player.setFrame(p.frame);
      else shown.player.update(p.time ?? this.time);
      if (!this.interpolate) {
        const { lower, upper, head } = shown.player.parts;
        for (const part of [lower, upper, head]) for (const m of part.models) snap(m);
      }
    } else if (shown.objects[0]) {
      const o = shown.objects[0];
      if (p.frame !== undefined) o.frame = Math.min(p.frame, o.numFrames - 1);
      else o.frame = (this.time / 100) % Math.max(1, o.numFrames - 1);
      snap(o);
    }
  }

  /**
   * The outline's visible lines as drawn by `renderer` (the page's, or the element's shared
   * one), `width` x `height` device pixels, as SVG: what *Save SVG*, `toSVG()` and
   * `render --out x.svg` write. The SVG export is a module of its own (a chunk in a bundle),
   * imported on first use.
   */
  async outlineSVG(renderer: WebGLRenderer, width: number, height: number): Promise<OutlineSVG> {
    const { outlineSVG } = await import('../three/outline-svg.js');
    return outlineSVG(renderer, this.scene, this.camera, {
      width,
      height,
      title: this.shown?.label ?? 'md3-toon',
    });
  }

  /**
   * Aims the camera at what is shown (or at `box`), at its first frame, from the settings'
   * `yaw` and `pitch` (default: the same side every time). With a `margin`, the box fits the
   * picture less that margin; `fit` names more views the same distance must fit too (a
   * turntable's, so that every view has one scale). The camera's aspect must be the view's
   * already.
   */
  frame(box?: Box3, fit: readonly ViewAngles[] = []): void {
    if (!this.shown) return;
    this.shown.root.updateMatrixWorld(true);
    box ??= new Box3().setFromObject(this.shown.root);
    if (box.isEmpty()) return;
    const center = box.getCenter(new Vector3());
    const { yaw, pitch, margin } = this.params;
    // Back off further in a portrait view (a phone), where the width is what limits.
    const size = box.getSize(new Vector3()).length() * Math.max(1, 1 / this.camera.aspect);
    const lens = { fov: this.camera.fov, aspect: this.camera.aspect };
    const distance =
      margin === undefined
        ? defaultDistance(box, this.camera.aspect)
        : Math.max(
            ...[{ yaw, pitch }, ...fit].map((v) =>
              fitDistance(box, viewDirection(v), lens, margin),
            ),
          );
    this.target.copy(center);
    this.framedDistance = distance;
    this.camera.position.copy(center).add(viewDirection({ yaw, pitch }).multiplyScalar(distance));
    this.camera.near = size / 100;
    this.camera.far = Math.max(size * 10, distance + size);
    this.camera.lookAt(center);
    this.camera.updateProjectionMatrix();
    if (this.controls) {
      this.controls.target.copy(center);
      this.controls.update();
    }
  }

  /**
   * Frames what is shown as {@link show} does: on the first frame of its animation, whatever
   * the viewer's time or `frame` (a player's fixed `time` stays), so that the view is the same
   * on every load; `box` (a function of the posed model) and `fit` as {@link frame} takes them.
   */
  reframe(box?: (shown: Object3D) => Box3, fit: readonly ViewAngles[] = []): void {
    if (!this.shown) return;
    const fixed = this.params.frame;
    const time = this.time;
    this.params.frame = undefined;
    this.time = 0;
    this.update(this.#last);
    this.shown.root.updateMatrixWorld(true);
    this.frame(box?.(this.shown.root), fit);
    this.params.frame = fixed;
    this.time = time;
    this.update(this.#last);
  }

  /**
   * Turns the camera to `angles` around the last framing's target, at its distance: another
   * view of one framing (a turntable's cell), the scale unchanged.
   */
  aim(angles: ViewAngles): void {
    this.camera.position
      .copy(this.target)
      .add(viewDirection(angles).multiplyScalar(this.framedDistance));
    this.camera.lookAt(this.target);
    this.controls?.update();
  }

  /** Counts for the information panel. */
  info(): { surfaces: number; vertices: number; triangles: number; frames: number } {
    const objects: MD3Object[] = [];
    const shown = this.shown;
    if (shown?.player) objects.push(shown.player.lower, shown.player.upper, shown.player.head);
    else if (shown) objects.push(...shown.objects);
    let surfaces = 0;
    let vertices = 0;
    let triangles = 0;
    let frames = 0;
    for (const o of objects) {
      frames = Math.max(frames, o.numFrames);
      for (const s of o.model.surfaces) {
        surfaces++;
        vertices += s.numVerts;
        triangles += s.indices.length / 3;
      }
    }
    return { surfaces, vertices, triangles, frames };
  }

  #removeHelpers(): void {
    for (const h of this.#helpers) {
      h.removeFromParent();
      (h as { dispose?(): void }).dispose?.();
    }
    this.#helpers = [];
  }

  /** Takes what is shown out of the scene and frees it. */
  #removeShown(): void {
    if (this.shown) {
      this.scene.remove(this.shown.root);
      // Kept until the next draw: three.js frees a shader program with the last material using
      // it, so a build freed before its successor is drawn makes every program compile again
      // (a player's 3-6 programs, 20-60 ms each on SwiftShader, at each pick of a batch).
      this.afterDraw();
      this.#retired.push(this.shown);
      this.shown = undefined;
    }
  }

  /**
   * Frees what the last show or rebuild replaced; the face calls it after each draw (what was
   * replaced is never drawn again; its programs are the new build's by then).
   */
  afterDraw(): void {
    // Called every frame: nothing allocated when nothing was replaced.
    if (this.#retired.length === 0) return;
    for (const old of this.#retired) disposeShown(old);
    this.#retired.length = 0;
  }

  /** Keeps the debug helpers (the bounding box) on what is shown (call before drawing). */
  updateHelpers(): void {
    for (const h of this.#helpers) (h as { update?(): void }).update?.();
  }

  /**
   * Frees everything this stage made on the GPU: what is shown, its content's textures and the
   * stroke texture. The stage can show something again afterwards.
   */
  dispose(): void {
    this.#removeHelpers();
    this.#removeShown();
    this.afterDraw();
    this.#dropPrepared();
    if (this.source?.kind === 'content') releaseContent(this.source);
    this.source = undefined;
    this.#strokes?.dispose();
    this.#strokes = undefined;
    this.#strokesBuckets = 0;
  }
}

/** Frees a build's objects (their geometry and materials; the content's textures stay). */
function disposeShown(shown: Shown): void {
  for (const o of shown.objects) o.dispose();
  shown.player?.dispose();
  if (shown.weapon) disposeWeapon(shown.weapon);
}

/** A build {@link Stage.prepare} started: of which pick of which content, with which build key. */
interface Prepared {
  content: ContentCache;
  pick: string;
  key: string;
  build: Promise<Shown>;
}

/** Frees a prepared build once it is done (one that failed holds nothing). */
function dropBuild(prepared: Prepared): void {
  void prepared.build.then(disposeShown, () => {});
}
