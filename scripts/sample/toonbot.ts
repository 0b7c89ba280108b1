/**
 * "toonbot", the bundled sample player: lower/upper/head MD3s joined by tag_torso and tag_head,
 * animated walk, gesture and idle frames, two surfaces per part with their own textures, skins
 * and an animation.cfg. Built only through the project's own writer; deterministic.
 */
import { decodeNormal, encodeNormal } from '../../src/formats/md3/normals.js';
import type { MD3Frame, MD3Model, MD3Surface, MD3Tags } from '../../src/formats/md3/types.js';
import { writeMD3 } from '../../src/formats/md3/write.js';
import { ellipsoid, type Mesh, merge, type Pose, REST, type V3 } from './geometry.js';
import { writeTGA } from './tga.js';

export const SAMPLE_DIR = 'models/players/toonbot';
const tex = (name: string) => `${SAMPLE_DIR}/${name}.tga`;

const PITCH: V3 = [0, 1, 0]; // about Quake Y: swings a limb forward and back
const ROLL: V3 = [1, 0, 0]; // about Quake X: lifts an arm sideways

/** Lower frames: 0 rest (the BOTH_ animations), 1-4 walk cycle, 5-6 idle. */
const LOWER_FRAMES = ['rest', 'walk1', 'walk2', 'walk3', 'walk4', 'idle1', 'idle2'];
/** Upper frames: 0 rest, 1-4 gesture (wave), 5-6 stand (breathing). */
const UPPER_FRAMES = ['rest', 'wave1', 'wave2', 'wave3', 'wave4', 'stand1', 'stand2'];

const deg = (d: number) => (d * Math.PI) / 180;

function legSwing(frame: number): number {
  if (frame >= 1 && frame <= 4)
    return deg(28) * Math.sin(((frame - 1) * Math.PI) / 2 + Math.PI / 8);
  if (frame === 6) return deg(3);
  return 0;
}

function hipBob(frame: number): number {
  if (frame >= 1 && frame <= 4)
    return 0.75 * Math.abs(Math.cos(((frame - 1) * Math.PI) / 2 + Math.PI / 8));
  return frame === 6 ? -0.25 : 0;
}

function surface(name: string, shader: string, mesh: Mesh): MD3Surface {
  const numFrames = mesh.frames.length;
  const numVerts = mesh.st.length / 2;
  const positions = new Float32Array(numFrames * numVerts * 3);
  const packedNormals = new Uint16Array(numFrames * numVerts);
  mesh.frames.forEach((f, k) => {
    for (let v = 0; v < numVerts; v++) {
      for (let c = 0; c < 3; c++) {
        // Store exactly what the file can hold (1/64 units), so parse(write(m)) equals m.
        positions[(k * numVerts + v) * 3 + c] = Math.round(f.positions[v * 3 + c] * 64) / 64;
      }
      packedNormals[k * numVerts + v] = encodeNormal(
        f.normals[v * 3],
        f.normals[v * 3 + 1],
        f.normals[v * 3 + 2],
      );
    }
  });
  const normals = new Float32Array(numFrames * numVerts * 3);
  packedNormals.forEach((code, i) => {
    normals.set(decodeNormal(code), i * 3);
  });
  return {
    name,
    flags: 0,
    numFrames,
    numVerts,
    shaders: [{ name: shader, index: 0 }],
    indices: new Uint32Array(mesh.indices),
    st: new Float32Array(mesh.st),
    positions,
    normals,
    packedNormals,
  };
}

function frames(names: string[], surfaces: MD3Surface[]): MD3Frame[] {
  return names.map((name, f) => {
    const min: V3 = [Infinity, Infinity, Infinity];
    const max: V3 = [-Infinity, -Infinity, -Infinity];
    let radius = 0;
    for (const s of surfaces) {
      for (let v = 0; v < s.numVerts; v++) {
        const o = (f * s.numVerts + v) * 3;
        for (let c = 0; c < 3; c++) {
          min[c] = Math.min(min[c], s.positions[o + c]);
          max[c] = Math.max(max[c], s.positions[o + c]);
        }
        radius = Math.max(
          radius,
          Math.hypot(s.positions[o], s.positions[o + 1], s.positions[o + 2]),
        );
      }
    }
    return { min, max, localOrigin: [0, 0, 0], radius: Math.fround(radius), name };
  });
}

/** Tags from per-frame [name, origin, pitch angle] triples. */
function tags(
  names: string[],
  numFrames: number,
  at: (tag: number, frame: number) => { origin: V3; pitch: number },
): MD3Tags {
  const origins = new Float32Array(numFrames * names.length * 3);
  const axes = new Float32Array(numFrames * names.length * 9);
  for (let f = 0; f < numFrames; f++) {
    names.forEach((_, t) => {
      const { origin, pitch } = at(t, f);
      const i = f * names.length + t;
      origins.set(origin, i * 3);
      const c = Math.cos(pitch);
      const s = Math.sin(pitch);
      // Rows: forward, left, up, pitched about the left axis.
      axes.set([c, 0, -s, 0, 1, 0, s, 0, c], i * 9);
    });
  }
  return { names, origins, axes };
}

function model(
  name: string,
  frameNames: string[],
  surfaces: MD3Surface[],
  tagData: MD3Tags,
): MD3Model {
  return {
    name,
    flags: 0,
    numSkins: 0,
    frames: frames(frameNames, surfaces),
    tags: tagData,
    surfaces,
  };
}

export function lowerModel(): MD3Model {
  const n = LOWER_FRAMES.length;
  // Legs and feet swing together about the hip joint and bob with the hips.
  const stride = (side: 1 | -1): Pose[] =>
    Array.from({ length: n }, (_, f) => ({
      axis: PITCH,
      angle: legSwing(f) * side,
      pivot: [0, 4 * side, -2],
      offset: [0, 0, hipBob(f)],
    }));
  const leg = (side: 1 | -1) =>
    ellipsoid(
      { center: [0, 4 * side, -12], radii: [3.4, 3.2, 11], segments: [12, 8] },
      stride(side),
    );
  const feet = (side: 1 | -1) =>
    ellipsoid(
      { center: [2, 4 * side, -22.5], radii: [5, 3.4, 1.8], segments: [10, 6] },
      stride(side),
    );
  const hips = ellipsoid(
    { center: [0, 0, -1], radii: [5, 8, 4], segments: [14, 8] },
    Array.from({ length: n }, (_, f): Pose => ({ ...REST, offset: [0, 0, hipBob(f)] })),
  );
  const surfaces = [
    surface('l_legs', tex('legs'), merge([leg(1), leg(-1), feet(1), feet(-1)])),
    surface('l_hips', tex('hips'), hips),
  ];
  return model(
    'models/players/toonbot/lower.md3',
    LOWER_FRAMES,
    surfaces,
    tags(['tag_torso'], n, (_, f) => ({
      origin: [0, 0, 2 + hipBob(f)],
      pitch: f >= 1 && f <= 4 ? deg(4) : 0,
    })),
  );
}

function armLift(frame: number): number {
  // The right arm waves: up and back down over the gesture.
  return [0, 70, 110, 130, 90, 0, 0][frame] ?? 0;
}

export function upperModel(): MD3Model {
  const n = UPPER_FRAMES.length;
  const breathe = (f: number) => (f === 6 ? 0.4 : 0);
  const torso = ellipsoid(
    { center: [0, 0, 9], radii: [5, 8, 10], segments: [14, 10] },
    Array.from({ length: n }, (_, f): Pose => ({ ...REST, offset: [0, 0, breathe(f)] })),
  );
  const arm = (side: 1 | -1) =>
    ellipsoid(
      { center: [0, 10.5 * side, 8], radii: [2.6, 2.6, 8], segments: [10, 8] },
      Array.from(
        { length: n },
        (_, f): Pose => ({
          axis: ROLL,
          angle: side === -1 ? -deg(armLift(f)) : 0,
          pivot: [0, 10 * side, 15],
          offset: [0, 0, breathe(f)],
        }),
      ),
    );
  const surfaces = [
    surface('u_torso', tex('torso'), torso),
    surface('u_arms', tex('arms'), merge([arm(1), arm(-1)])),
  ];
  return model(
    'models/players/toonbot/upper.md3',
    UPPER_FRAMES,
    surfaces,
    tags(['tag_head', 'tag_weapon', 'tag_torso'], n, (t, f) => {
      if (t === 0)
        return { origin: [0, 0, 19 + breathe(f)], pitch: f >= 1 && f <= 4 ? -deg(6) : 0 };
      if (t === 1) return { origin: [3, -10.5, 0 + breathe(f)], pitch: 0 };
      return { origin: [0, 0, 0], pitch: 0 };
    }),
  );
}

export function headModel(): MD3Model {
  const head = ellipsoid({ center: [0, 0, 6.5], radii: [6, 6, 6.5], segments: [16, 12] }, [REST]);
  const visor = ellipsoid({ center: [4.4, 0, 7.5], radii: [2.4, 4.8, 1.9], segments: [12, 6] }, [
    REST,
  ]);
  return model(
    'models/players/toonbot/head.md3',
    ['head'],
    [surface('h_head', tex('head'), head), surface('h_visor', tex('visor'), visor)],
    tags(['tag_head'], 1, () => ({ origin: [0, 0, 0], pitch: 0 })),
  );
}

type RGB = [number, number, number];
const TEXTURE_SIZE = 32;

/** Each texture is one base colour with a pattern, so its average colour is well defined. */
const TEXTURES: Record<string, (x: number, y: number) => RGB> = {
  legs: (_x, y) => (y % 8 < 6 ? [46, 92, 190] : [30, 60, 130]),
  hips: (x, y) => ((x >> 2) % 2 === (y >> 2) % 2 ? [70, 70, 80] : [96, 96, 108]),
  torso: (x, y) => (Math.hypot(Math.min(x, 32 - x), y - 12) < 6 ? [250, 210, 40] : [200, 40, 40]),
  torso_green: (x, y) =>
    Math.hypot(Math.min(x, 32 - x), y - 12) < 6 ? [250, 250, 250] : [60, 170, 70],
  arms: (_x, y) => (y < 4 ? [90, 90, 100] : [236, 180, 140]),
  head: (x) => (x % 16 < 2 ? [220, 200, 80] : [245, 225, 110]),
  visor: (_x, y) => [20, 160 + y * 2, 200 + y],
};

const CFG = `// toonbot animation.cfg: the engine's format (see cg_players.c, CG_ParseAnimationFile).
// Frame numbers run over BOTH, TORSO then LEGS frames; lower.md3 stores only BOTH and LEGS
// frames, so LEGS rows are shifted down by first(LEGS_WALKCR) - first(TORSO_GESTURE) = 6.
sex m
footsteps boot
headoffset 0 0 0

// first num loop fps
0	1	0	10		// BOTH_DEATH1
0	1	0	10		// BOTH_DEAD1
0	1	0	10		// BOTH_DEATH2
0	1	0	10		// BOTH_DEAD2
0	1	0	10		// BOTH_DEATH3
0	1	0	10		// BOTH_DEAD3

1	4	4	6		// TORSO_GESTURE
1	2	0	10		// TORSO_ATTACK
1	2	0	10		// TORSO_ATTACK2
5	1	0	10		// TORSO_DROP
5	1	0	10		// TORSO_RAISE
5	2	2	2		// TORSO_STAND
5	2	2	2		// TORSO_STAND2

7	4	4	8		// LEGS_WALKCR
7	4	4	8		// LEGS_WALK
7	4	4	12		// LEGS_RUN
7	-4	4	8		// LEGS_BACK
7	4	4	6		// LEGS_SWIM
11	1	0	10		// LEGS_JUMP
11	1	0	10		// LEGS_LAND
11	1	0	10		// LEGS_JUMPB
11	1	0	10		// LEGS_LANDB
11	2	2	2		// LEGS_IDLE
11	2	2	2		// LEGS_IDLECR
11	2	0	6		// LEGS_TURN
`;

function skin(entries: [string, string][]): string {
  return `${entries.map(([s, p]) => `${s},${p}`).join('\n')}\n`;
}

/** Every file of the sample, path (under public/) to contents. */
export function makeSample(): Map<string, Uint8Array | string> {
  const files = new Map<string, Uint8Array | string>();
  files.set(`${SAMPLE_DIR}/lower.md3`, writeMD3(lowerModel()));
  files.set(`${SAMPLE_DIR}/upper.md3`, writeMD3(upperModel()));
  files.set(`${SAMPLE_DIR}/head.md3`, writeMD3(headModel()));
  for (const [name, rgb] of Object.entries(TEXTURES)) {
    files.set(tex(name), writeTGA(TEXTURE_SIZE, TEXTURE_SIZE, rgb));
  }
  files.set(`${SAMPLE_DIR}/animation.cfg`, CFG);
  const lower = skin([
    ['tag_torso', ''],
    ['l_legs', tex('legs')],
    ['l_hips', tex('hips')],
  ]);
  const head = skin([
    ['tag_head', ''],
    ['h_head', tex('head')],
    ['h_visor', tex('visor')],
  ]);
  const upper = (torso: string) =>
    skin([
      ['tag_head', ''],
      ['tag_weapon', ''],
      ['tag_torso', ''],
      ['u_torso', tex(torso)],
      ['u_arms', tex('arms')],
    ]);
  files.set(`${SAMPLE_DIR}/lower_default.skin`, lower);
  files.set(`${SAMPLE_DIR}/upper_default.skin`, upper('torso'));
  files.set(`${SAMPLE_DIR}/head_default.skin`, head);
  files.set(`${SAMPLE_DIR}/lower_green.skin`, lower);
  files.set(`${SAMPLE_DIR}/upper_green.skin`, upper('torso_green'));
  files.set(`${SAMPLE_DIR}/head_green.skin`, head);
  return files;
}
