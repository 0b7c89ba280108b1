/**
 * The render benchmark's page (bench/render.html, built and served by bench/render.ts).
 *
 * Two ways to draw the same animated MD3 part, in the same canvas, one after the other:
 *  - `md3Object`: this project's MD3Object (frames in an RGBA16I texture, cel ShaderMaterial,
 *    back-face outline as screen-space quads);
 *  - `morphOutlineEffect`: three.js's own way, as MD2Loader builds it: one absolute morph target
 *    (position and normal) per frame, MeshToonMaterial with a 2-tone gradient map, drawn through
 *    OutlineEffect (a second, inverted-hull pass).
 * Each is timed on the full model and on a 1-frame copy of it (same vertices and triangles).
 * Besides them: `floor`, the static-mesh floor (frame 0 as plain meshes, no morph targets,
 * MeshToonMaterial through OutlineEffect), and each way split into its passes (`*NoOutline`,
 * `*OutlineOnly`), with `clearOnly`, the frame's fixed cost.
 */
import {
  AmbientLight,
  Box3,
  BufferAttribute,
  BufferGeometry,
  Color,
  DataTexture,
  DirectionalLight,
  Mesh,
  MeshToonMaterial,
  NearestFilter,
  type Object3D,
  PerspectiveCamera,
  RedFormat,
  Scene,
  Vector3,
} from 'three';
import { OutlineEffect } from 'three/examples/jsm/effects/OutlineEffect.js';
import { indicesToCCW, positionsToYUp, stToUV } from '../src/formats/md3/coords.js';
import { parseMD3 } from '../src/formats/md3/read.js';
import type { MD3Model } from '../src/formats/md3/types.js';
import { loadSubdivisionKernel } from '../src/geometry/subdivide/index.js';
import { MD3Object } from '../src/three/md3-object.js';
import type { RGB } from '../src/toon/ramp.js';
import { benchRenderer } from './gl-page.js';
import type {
  GpuBytes,
  ModeTiming,
  RenderBenchPage,
  RenderPageOptions,
  RenderPageResult,
} from './render-types.js';
import { round, summarize } from './stats.js';

const COLOR: RGB = [0.8, 0.55, 0.35];

/** Frame 0 of the model only: the same vertices and triangles, one frame and its tags. */
function firstFrameOnly(model: MD3Model): MD3Model {
  const tagCount = model.tags.names.length;
  return {
    ...model,
    frames: model.frames.slice(0, 1),
    tags: {
      names: model.tags.names,
      origins: model.tags.origins.slice(0, tagCount * 3),
      axes: model.tags.axes.slice(0, tagCount * 9),
    },
    surfaces: model.surfaces.map((s) => ({
      ...s,
      numFrames: 1,
      positions: s.positions.slice(0, s.numVerts * 3),
      normals: s.normals.slice(0, s.numVerts * 3),
      packedNormals: s.packedNormals.slice(0, s.numVerts),
    })),
  };
}

interface Mode {
  /** Shows animation time `value` (in frames). */
  setFrame(value: number): void;
  render(): void;
  numFrames: number;
}

/**
 * A mesh per surface with every frame as an absolute morph target, as MD2Loader does; with
 * `morph` false, frame 0 alone as a plain BufferGeometry (the static-mesh floor).
 */
function morphMeshes(model: MD3Model, gradientMap: DataTexture, morph = true): Mesh[] {
  return model.surfaces.map((s) => {
    const n = s.numVerts * 3;
    const geometry = new BufferGeometry();
    geometry.setAttribute(
      'position',
      new BufferAttribute(positionsToYUp(s.positions.slice(0, n)), 3),
    );
    geometry.setAttribute('normal', new BufferAttribute(positionsToYUp(s.normals.slice(0, n)), 3));
    geometry.setAttribute('uv', new BufferAttribute(stToUV(s.st), 2));
    geometry.setIndex(new BufferAttribute(indicesToCCW(s.indices), 1));
    const material = new MeshToonMaterial({ color: new Color(...COLOR), gradientMap });
    if (!morph) {
      geometry.computeBoundingSphere();
      const mesh = new Mesh(geometry, material);
      mesh.name = s.name;
      return mesh;
    }
    const positions: BufferAttribute[] = [];
    const normals: BufferAttribute[] = [];
    for (let f = 0; f < s.numFrames; f++) {
      const from = f * n;
      positions.push(new BufferAttribute(positionsToYUp(s.positions.slice(from, from + n)), 3));
      normals.push(new BufferAttribute(positionsToYUp(s.normals.slice(from, from + n)), 3));
    }
    geometry.morphAttributes.position = positions;
    geometry.morphAttributes.normal = normals;
    geometry.computeBoundingSphere();
    const mesh = new Mesh(geometry, material);
    mesh.name = s.name;
    mesh.updateMorphTargets();
    return mesh;
  });
}

function attributeBytes(geometry: BufferGeometry): Record<string, number> {
  const out: Record<string, number> = {};
  for (const [name, attribute] of Object.entries(geometry.attributes)) {
    out[name] = (attribute as BufferAttribute).array.byteLength;
  }
  if (geometry.index) out.index = geometry.index.array.byteLength;
  return out;
}

function add(parts: Record<string, number>, key: string, bytes: number): void {
  parts[key] = (parts[key] ?? 0) + bytes;
}

function total(parts: Record<string, number>): GpuBytes {
  return { parts, total: Object.values(parts).reduce((a, b) => a + b, 0) };
}

/** Frame textures, the cel mesh's buffers and the outline's quad buffers (ramps apart). */
function md3ObjectBytes(object: MD3Object): { counted: GpuBytes; ramps: number } {
  const parts: Record<string, number> = {};
  let ramps = 0;
  for (const s of object.surfaces) {
    add(parts, 'frameTextures', (s.frame.md3Frames.value.image.data as Int16Array).byteLength);
    for (const [name, bytes] of Object.entries(attributeBytes(s.cel.geometry))) {
      add(parts, `cel.${name}`, bytes);
    }
    if (s.outline) {
      for (const [name, bytes] of Object.entries(attributeBytes(s.outline.geometry))) {
        add(parts, `outline.${name}`, bytes);
      }
    }
    const ramp = s.cel.material.uniforms.ramp?.value as DataTexture | undefined;
    if (ramp?.image?.data) ramps += (ramp.image.data as Uint8Array).byteLength;
  }
  return { counted: total(parts), ramps };
}

/**
 * Morph meshes: base attributes, the morph attributes as stored (frames × verts × 24 bytes), and
 * what three.js actually uploads on WebGL2: one RGBA32F texture array (WebGLMorphtargets), 16
 * bytes per vertex per attribute (position, normal) per frame.
 */
function morphBytes(meshes: Mesh[], maxTextureSize: number): GpuBytes & { morphTexture: number } {
  const parts: Record<string, number> = {};
  let morphTexture = 0;
  for (const mesh of meshes) {
    const geometry = mesh.geometry;
    for (const [name, bytes] of Object.entries(attributeBytes(geometry))) add(parts, name, bytes);
    let morph = 0;
    for (const list of Object.values(geometry.morphAttributes)) {
      for (const a of list) morph += (a as BufferAttribute).array.byteLength;
    }
    add(parts, 'morphAttributes', morph);
    const count = geometry.morphAttributes.position?.length ?? 0;
    let width = geometry.attributes.position.count * 2;
    let height = 1;
    if (width > maxTextureSize) {
      height = Math.ceil(width / maxTextureSize);
      width = maxTextureSize;
    }
    morphTexture += width * height * 16 * count;
  }
  return { ...total(parts), morphTexture };
}

function frame(): Promise<void> {
  return new Promise((resolve) => requestAnimationFrame(() => resolve()));
}

const page: RenderBenchPage = {
  async run(options: RenderPageOptions): Promise<RenderPageResult> {
    const canvas = document.querySelector<HTMLCanvasElement>('#view')!;
    const bytes = new Uint8Array(await (await fetch(options.modelUrl)).arrayBuffer());
    const full = parseMD3(bytes);
    const single = firstFrameOnly(full);
    // Sketch mode's CPU cut in the WebAssembly kernel, as the page and the element load it first.
    await loadSubdivisionKernel();

    const { renderer, finish, coveredPixels, webgl } = benchRenderer(canvas, options);
    const maxTextureSize = renderer.capabilities.maxTextureSize;

    // The camera frames frame 0's bounds (file coordinates turned Y up), 80% of the height.
    const box = new Box3();
    for (const s of full.surfaces) {
      const p = positionsToYUp(s.positions.slice(0, s.numVerts * 3));
      for (let i = 0; i < p.length; i += 3)
        box.expandByPoint(new Vector3(p[i], p[i + 1], p[i + 2]));
    }
    const center = box.getCenter(new Vector3());
    const size = box.getSize(new Vector3());
    const camera = new PerspectiveCamera(40, options.width / options.height, 1, 1000);
    const half = (Math.max(size.y, size.x / camera.aspect) / 2) * 1.25;
    const distance = half / Math.tan((camera.fov * Math.PI) / 360) + size.z / 2;
    camera.position.set(center.x + distance * 0.35, center.y, center.z + distance);
    camera.lookAt(center);
    camera.updateMatrixWorld();

    /** `outline`: with it, without it (`false`), or the outline alone, no cel pass (`'only'`). */
    const md3Mode = (
      model: MD3Model,
      outline: boolean | 'only' = true,
      sketch?: 'cpu' | 'gpu',
    ): Mode & { object: MD3Object } => {
      const scene = new Scene();
      const object = new MD3Object(model, {
        look: () => ({ color: COLOR }),
        ...(outline ? {} : { outline: { mode: 'none' as const } }),
        ...(sketch ? { style: 'sketch' as const, sketch: { method: sketch, buckets: 4 } } : {}),
      });
      if (outline === 'only') for (const s of object.surfaces) s.cel.visible = false;
      scene.add(object);
      return {
        object,
        numFrames: model.frames.length,
        setFrame: (value) => {
          object.frame = value;
        },
        render: () => renderer.render(scene, camera),
      };
    };

    const gradientMap = new DataTexture(new Uint8Array([90, 255]), 2, 1, RedFormat);
    gradientMap.minFilter = NearestFilter;
    gradientMap.magFilter = NearestFilter;
    gradientMap.generateMipmaps = false;
    gradientMap.needsUpdate = true;
    // OutlineEffect's thickness is in clip space (its default 0.003 is ~1 px here): ~3 px, as
    // MD3Object's default 3 CSS px.
    const effect = new OutlineEffect(renderer, { defaultThickness: 3 / (options.height / 2) });

    const toonScene = (meshes: Mesh[]): Scene => {
      const scene = new Scene();
      scene.add(new AmbientLight(0xffffff, 0.6));
      const light = new DirectionalLight(0xffffff, 2);
      light.position.set(1, 2, 3);
      scene.add(light);
      for (const m of meshes) scene.add(m as Object3D);
      return scene;
    };
    /** What a toon scene draws: both passes, the toon pass alone, or the outline pass alone. */
    const toonRender = (scene: Scene, outline: boolean | 'only'): (() => void) => {
      if (outline === 'only') {
        return () => {
          renderer.clear();
          effect.renderOutline(scene, camera);
        };
      }
      return outline ? () => effect.render(scene, camera) : () => renderer.render(scene, camera);
    };

    /**
     * The static-mesh floor: frame 0 of the same model as plain meshes (no morph targets),
     * MeshToonMaterial, through OutlineEffect; nothing changes from frame to frame.
     */
    const floorMode = (model: MD3Model, outline: boolean | 'only'): Mode => {
      const scene = toonScene(morphMeshes(model, gradientMap, false));
      return { numFrames: 1, setFrame: () => {}, render: toonRender(scene, outline) };
    };

    const morphMode = (model: MD3Model, outline: boolean): Mode & { meshes: Mesh[] } => {
      const meshes = morphMeshes(model, gradientMap);
      const scene = toonScene(meshes);
      const last = model.frames.length - 1;
      let prevA = 0;
      let prevB = 0;
      return {
        meshes,
        numFrames: model.frames.length,
        setFrame: (value) => {
          const a = Math.min(Math.floor(value), last);
          const b = Math.min(a + 1, last);
          const t = value - Math.floor(value);
          for (const m of meshes) {
            const influences = m.morphTargetInfluences!;
            influences[prevA] = 0;
            influences[prevB] = 0;
            influences[a] = 1 - t;
            influences[b] += t;
          }
          prevA = a;
          prevB = b;
        },
        render: toonRender(scene, outline),
      };
    };

    /** Renders `count` frames after `warmup` untimed ones, one per animation frame. */
    // A profiler driving the page (bench/render-profile.ts) reads the GPU process's CPU time
    // around each mode's timed frames: awaited when it exposes this function.
    const mark = (window as unknown as { md3BenchMark?: (name: string, edge: string) => unknown })
      .md3BenchMark;
    const measure = async (
      name: string,
      mode: Mode,
      warmup: number,
      count: number,
      into: { wall: number[]; js: number[]; drawCalls: number; triangles: number },
    ): Promise<void> => {
      let value = 0;
      const span = Math.max(1, mode.numFrames - 1);
      for (let i = 0; i < warmup + count; i++) {
        if (i === warmup && mark) await mark(name, 'start');
        await frame();
        const t0 = performance.now();
        mode.setFrame(value);
        renderer.info.reset();
        mode.render();
        const t1 = performance.now();
        finish();
        const t2 = performance.now();
        value = (value + options.step) % span;
        if (i >= warmup) {
          into.js.push(t1 - t0);
          into.wall.push(t2 - t0);
        }
        into.drawCalls = renderer.info.render.calls;
        into.triangles = renderer.info.render.triangles;
      }
      if (mark) await mark(name, 'end');
    };

    const a = md3Mode(full);
    const b = morphMode(full, true);
    const allModes: [string, Mode][] = [
      ['md3Object', a],
      ['morphOutlineEffect', b],
      ['md3Object1Frame', md3Mode(single)],
      ['morphOutlineEffect1Frame', morphMode(single, true)],
      ['md3ObjectNoOutline', md3Mode(full, false)],
      ['morphNoOutline', morphMode(full, false)],
      // The static-mesh floor (issue 19), and each way split into its passes.
      ['floor', floorMode(single, true)],
      ['floorNoOutline', floorMode(single, false)],
      ['floorOutlineOnly', floorMode(single, 'only')],
      ['md3ObjectOutlineOnly', md3Mode(full, 'only')],
      // Sketch mode, 4 buckets, with the outline: the report's CPU subdivision redone every
      // frame (the animation moves on each one) against the per-pixel buckets.
      ['sketchCPU', md3Mode(full, true, 'cpu')],
      ['sketchGPU', md3Mode(full, true, 'gpu')],
      // The frame's fixed cost: the clear and the 1-pixel read, nothing drawn.
      ['clearOnly', { numFrames: 1, setFrame: () => {}, render: () => renderer.clear() }],
    ];
    const modeList = options.modes
      ? allModes.filter(([name]) => options.modes!.includes(name))
      : allModes;
    // OutlineEffect renders twice: count both passes' draws.
    renderer.info.autoReset = false;
    const acc = new Map(
      modeList.map(([name]) => [
        name,
        { wall: [] as number[], js: [] as number[], drawCalls: 0, triangles: 0 },
      ]),
    );
    // Rounds in alternating order (ABC…, …CBA), so that drift of the machine falls on all modes.
    const perRound = Math.ceil(options.frames / options.rounds);
    for (let r = 0; r < options.rounds; r++) {
      const order = r % 2 === 0 ? modeList : [...modeList].reverse();
      for (const [name, mode] of order)
        await measure(name, mode, options.warmupFrames, perRound, acc.get(name)!);
    }
    // A check that each mode draws something: pixels not of the clear colour, at frame 0.
    const covered = new Map<string, number>();
    for (const [name, mode] of modeList) {
      mode.setFrame(0);
      mode.render();
      covered.set(name, coveredPixels());
    }
    const modes: Record<string, ModeTiming> = {};
    for (const [name, t] of acc) {
      modes[name] = {
        wallMs: summarize(t.wall, 3),
        jsMs: summarize(t.js, 3),
        drawCalls: t.drawCalls,
        triangles: t.triangles,
        coveredPixels: covered.get(name) ?? 0,
        samples: { wallMs: t.wall.map((v) => round(v, 3)), jsMs: t.js.map((v) => round(v, 3)) },
      };
    }

    const aBytes = md3ObjectBytes(a.object);
    const bBytes = morphBytes(b.meshes, maxTextureSize);
    const verts = full.surfaces.reduce((n, s) => n + s.numVerts, 0);
    return {
      crossOriginIsolated: window.crossOriginIsolated,
      webgl: { ...webgl, maxTextureSize },
      model: {
        frames: full.frames.length,
        surfaces: full.surfaces.length,
        verts,
        triangles: full.surfaces.reduce((n, s) => n + s.indices.length / 3, 0),
        fileBytes: bytes.byteLength,
      },
      modes,
      gpuBytes: {
        md3Object: aBytes.counted,
        md3ObjectRamps: total({ ramps: aBytes.ramps }),
        morph: { parts: bBytes.parts, total: bBytes.total },
        morphAsUploaded: total({
          ...Object.fromEntries(
            Object.entries(bBytes.parts).filter(([k]) => k !== 'morphAttributes'),
          ),
          morphTexture: bBytes.morphTexture,
        }),
      },
    };
  },
};

(window as unknown as { md3Bench: RenderBenchPage }).md3Bench = page;
