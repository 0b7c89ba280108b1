import { type Material, Matrix4, Mesh, Object3D } from 'three';
import { tagMatrixYUp } from '../formats/md3/coords.js';
import type { MD3Model } from '../formats/md3/types.js';
import { surfaceGeometry } from './geometry.js';

/** A model part as an Object3D: one mesh per surface, named after it. */
export function modelObject(
  model: MD3Model,
  materialFor: (surfaceName: string, shaders: readonly string[]) => Material,
  frame = 0,
): Object3D {
  const root = new Object3D();
  root.name = model.name;
  for (const surface of model.surfaces) {
    const mesh = new Mesh(
      surfaceGeometry(surface, frame),
      materialFor(
        surface.name,
        surface.shaders.map((s) => s.name),
      ),
    );
    mesh.name = surface.name;
    root.add(mesh);
  }
  return root;
}

/** The transform of tag `name` at `frame`, or undefined when the model has no such tag. */
export function tagMatrix(model: MD3Model, name: string, frame = 0): Matrix4 | undefined {
  const t = model.tags.names.indexOf(name);
  if (t < 0) return undefined;
  const index = frame * model.tags.names.length + t;
  return new Matrix4().fromArray(tagMatrixYUp(model.tags.origins, model.tags.axes, index));
}

/**
 * Attaches `child` to `parent` at the parent's tag, as the engine places a player's parts:
 * child world = parent world * tag * child local.
 */
export function attachAtTag(
  parent: Object3D,
  parentModel: MD3Model,
  tag: string,
  child: Object3D,
  frame = 0,
): boolean {
  const m = tagMatrix(parentModel, tag, frame);
  if (m === undefined) return false;
  const joint = new Object3D();
  joint.name = tag;
  joint.matrixAutoUpdate = false;
  joint.matrix.copy(m);
  joint.add(child);
  parent.add(joint);
  return true;
}
