import { BufferAttribute, BufferGeometry } from 'three';
import { indicesToCCW, positionsToYUp } from '../formats/md3/coords.js';
import type { MD3Surface } from '../formats/md3/types.js';

/**
 * One frame of an MD3 surface as a three.js geometry: Y up, counter-clockwise, uv with v = 1 - t
 * (Quake's t = 0 is the top of the image; three.js's v = 0 is the bottom).
 */
export function surfaceGeometry(surface: MD3Surface, frame = 0): BufferGeometry {
  const count = surface.numVerts * 3;
  const start = frame * count;
  const geometry = new BufferGeometry();
  geometry.setAttribute(
    'position',
    new BufferAttribute(positionsToYUp(surface.positions.subarray(start, start + count)), 3),
  );
  geometry.setAttribute(
    'normal',
    new BufferAttribute(positionsToYUp(surface.normals.subarray(start, start + count)), 3),
  );
  const uv = new Float32Array(surface.numVerts * 2);
  for (let i = 0; i < uv.length; i += 2) {
    uv[i] = surface.st[i];
    uv[i + 1] = 1 - surface.st[i + 1];
  }
  geometry.setAttribute('uv', new BufferAttribute(uv, 2));
  geometry.setIndex(new BufferAttribute(indicesToCCW(surface.indices), 1));
  geometry.name = surface.name;
  geometry.computeBoundingSphere();
  return geometry;
}
