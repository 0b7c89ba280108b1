/**
 * Tiny modelling kit for the sample character: ellipsoids posed by a rotation about a pivot,
 * merged into MD3 surfaces. Quake coordinates throughout (X forward, Y left, Z up).
 */

export type V3 = [number, number, number];

/** A rotation of `angle` radians about a unit `axis` through `pivot`, then a translation. */
export interface Pose {
  axis: V3;
  angle: number;
  pivot: V3;
  offset: V3;
}

export const REST: Pose = { axis: [0, 0, 1], angle: 0, pivot: [0, 0, 0], offset: [0, 0, 0] };

export interface Ellipsoid {
  center: V3;
  radii: V3;
  /** Longitude and latitude segments. */
  segments: [number, number];
}

/** One posed mesh: positions and normals of one frame, shared topology and st. */
export interface MeshFrame {
  positions: number[];
  normals: number[];
}

export interface Mesh {
  st: number[];
  /** Clockwise as seen from outside, as Quake 3 wants. */
  indices: number[];
  frames: MeshFrame[];
}

function rotate(v: V3, axis: V3, angle: number): V3 {
  // Rodrigues' formula.
  const [x, y, z] = axis;
  const c = Math.cos(angle);
  const s = Math.sin(angle);
  const d = (1 - c) * (x * v[0] + y * v[1] + z * v[2]);
  return [
    v[0] * c + (y * v[2] - z * v[1]) * s + x * d,
    v[1] * c + (z * v[0] - x * v[2]) * s + y * d,
    v[2] * c + (x * v[1] - y * v[0]) * s + z * d,
  ];
}

function applyPose(p: V3, pose: Pose): V3 {
  const local: V3 = [p[0] - pose.pivot[0], p[1] - pose.pivot[1], p[2] - pose.pivot[2]];
  const r = rotate(local, pose.axis, pose.angle);
  return [
    r[0] + pose.pivot[0] + pose.offset[0],
    r[1] + pose.pivot[1] + pose.offset[1],
    r[2] + pose.pivot[2] + pose.offset[2],
  ];
}

/** An ellipsoid with a UV seam (the seam column is duplicated, as MD3 exporters do). */
export function ellipsoid(shape: Ellipsoid, poses: readonly Pose[]): Mesh {
  const [lon, lat] = shape.segments;
  const [a, b, c] = shape.radii;
  const points: V3[] = [];
  const outward: V3[] = [];
  const st: number[] = [];
  for (let j = 0; j <= lat; j++) {
    const theta = (Math.PI * j) / lat; // 0 at the top
    for (let i = 0; i <= lon; i++) {
      const phi = (2 * Math.PI * i) / lon;
      const ux = Math.sin(theta) * Math.cos(phi);
      const uy = Math.sin(theta) * Math.sin(phi);
      const uz = Math.cos(theta);
      points.push([shape.center[0] + a * ux, shape.center[1] + b * uy, shape.center[2] + c * uz]);
      const n: V3 = [ux / a, uy / b, uz / c];
      const len = Math.hypot(n[0], n[1], n[2]);
      outward.push([n[0] / len, n[1] / len, n[2] / len]);
      st.push(i / lon, j / lat);
    }
  }
  const indices: number[] = [];
  const row = lon + 1;
  const emit = (p: number, q: number, r: number) => {
    // Orient clockwise from outside: flip when the right-handed normal points outwards.
    const [A, B, C] = [points[p], points[q], points[r]];
    const u = [B[0] - A[0], B[1] - A[1], B[2] - A[2]];
    const v = [C[0] - A[0], C[1] - A[1], C[2] - A[2]];
    const n = [u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]];
    const m = [
      (A[0] + B[0] + C[0]) / 3 - shape.center[0],
      (A[1] + B[1] + C[1]) / 3 - shape.center[1],
      (A[2] + B[2] + C[2]) / 3 - shape.center[2],
    ];
    if (n[0] * m[0] + n[1] * m[1] + n[2] * m[2] > 0) indices.push(p, r, q);
    else indices.push(p, q, r);
  };
  for (let j = 0; j < lat; j++) {
    for (let i = 0; i < lon; i++) {
      const p00 = j * row + i;
      const p01 = p00 + 1;
      const p10 = p00 + row;
      const p11 = p10 + 1;
      if (j > 0) emit(p00, p01, p11);
      if (j < lat - 1) emit(p00, p11, p10);
    }
  }
  const frames = poses.map((pose) => ({
    positions: points.flatMap((p) => applyPose(p, pose)),
    normals: outward.flatMap((n) => rotate(n, pose.axis, pose.angle)),
  }));
  return { st, indices, frames };
}

/** Concatenates meshes with the same frame count into one. */
export function merge(meshes: readonly Mesh[]): Mesh {
  const out: Mesh = {
    st: [],
    indices: [],
    frames: meshes[0].frames.map(() => ({ positions: [], normals: [] })),
  };
  for (const m of meshes) {
    const base = out.st.length / 2;
    out.st.push(...m.st);
    out.indices.push(...m.indices.map((i) => i + base));
    m.frames.forEach((f, k) => {
      out.frames[k].positions.push(...f.positions);
      out.frames[k].normals.push(...f.normals);
    });
  }
  return out;
}
