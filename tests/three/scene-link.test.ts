import {
  Color,
  DirectionalLight,
  Group,
  MeshDepthMaterial,
  MeshDistanceMaterial,
  PerspectiveCamera,
  Scene,
  Vector3,
} from 'three';
import { describe, expect, it } from 'vitest';
import { createCelMaterial, createFrameUniforms } from '../../src/three/cel-material.js';
import { createFrameTexture, packFrames } from '../../src/three/frame-texture.js';
import { MD3Object } from '../../src/three/md3-object.js';
import { createRampTexture } from '../../src/three/ramp-texture.js';
import { findDirectionalLight, SceneLight } from '../../src/three/scene-link.js';
import { buildRamp } from '../../src/toon/ramp.js';
import { makeModel } from '../utils/md3-fixtures.js';

function uniforms() {
  return { lightDirection: { value: new Vector3(0, 1, 0) }, lightColor: { value: new Color() } };
}

describe('SceneLight', () => {
  it('reads the first DirectionalLight: towards it from its target, colour times intensity', () => {
    const scene = new Scene();
    const group = new Group();
    const first = new DirectionalLight(0xff8000, 2);
    first.position.set(0, 0, 10);
    first.target.position.set(0, 0, 5);
    const second = new DirectionalLight();
    group.add(first);
    scene.add(group, first.target, second);
    scene.updateMatrixWorld(true);
    expect(findDirectionalLight(scene)).toBe(first);
    const u = uniforms();
    expect(new SceneLight('scene').read(scene, new PerspectiveCamera(), 'world', u)).toBe(true);
    expect(u.lightDirection.value.toArray()).toEqual([0, 0, 1]);
    expect(u.lightColor.value.r).toBeCloseTo(2);
    expect(u.lightColor.value.g).toBeCloseTo(new Color(0xff8000).g * 2);
    expect(u.lightColor.value.b).toBe(0);
  });

  it('gives the direction in view space for a view-space light', () => {
    const scene = new Scene();
    const light = new DirectionalLight();
    light.position.set(1, 0, 0);
    scene.add(light);
    const camera = new PerspectiveCamera();
    // Looking down -X from +X: the light, towards +X, is behind the camera (view +Z).
    camera.position.set(5, 0, 0);
    camera.lookAt(0, 0, 0);
    scene.add(camera);
    scene.updateMatrixWorld(true);
    const u = uniforms();
    new SceneLight(light).read(scene, camera, 'view', u);
    expect(u.lightDirection.value.x).toBeCloseTo(0);
    expect(u.lightDirection.value.z).toBeCloseTo(1);
  });

  it('leaves the uniforms alone without a light, and looks again once it left the scene', () => {
    const scene = new Scene();
    const u = uniforms();
    const reader = new SceneLight('scene');
    expect(reader.read(scene, new PerspectiveCamera(), 'world', u)).toBe(false);
    expect(u.lightDirection.value.toArray()).toEqual([0, 1, 0]);
    const a = new DirectionalLight();
    scene.add(a);
    expect(reader.lightOf(scene)).toBe(a);
    const b = new DirectionalLight();
    scene.add(b);
    a.removeFromParent();
    expect(reader.lightOf(scene)).toBe(b);
  });
});

describe('scene options on the materials', () => {
  const model = makeModel(2);
  const surface = model.surfaces[0];
  const frame = createFrameUniforms(createFrameTexture(packFrames(surface)), surface.numVerts);
  const ramp = createRampTexture(buildRamp([0.5, 0.5, 0.5]), 256);

  it('are off by default: no fog, no tone mapping, no lights', () => {
    const material = createCelMaterial(frame, { ramp });
    expect(material.fog).toBe(false);
    expect(material.toneMapped).toBe(false);
    expect(material.lights).toBe(false);
    expect(material.defines.MD3_RECEIVE_SHADOW).toBeUndefined();
  });

  it('turn on fog, tone mapping and shadow receiving with their uniforms', () => {
    const material = createCelMaterial(frame, {
      ramp,
      scene: { fog: true, toneMapped: true, receiveShadow: true },
    });
    expect(material.fog).toBe(true);
    expect(material.toneMapped).toBe(true);
    expect(material.lights).toBe(true);
    expect(material.defines.MD3_RECEIVE_SHADOW).toBe('');
    expect(material.uniforms.fogColor).toBeDefined();
    expect(material.uniforms.directionalLightShadows).toBeDefined();
    // The frame uniforms stay shared (animating the surface animates this material).
    expect(material.uniforms.md3FrameA).toBe(frame.md3FrameA);
  });
});

describe('MD3Object in a scene', () => {
  it('casts shadows through depth materials sharing the frame uniforms; the outline never', () => {
    const object = new MD3Object(makeModel(2), { scene: { castShadow: true } });
    const s = object.surfaces[0];
    expect(s.cel.castShadow).toBe(true);
    expect(s.cel.customDepthMaterial).toBeInstanceOf(MeshDepthMaterial);
    expect(s.cel.customDistanceMaterial).toBeInstanceOf(MeshDistanceMaterial);
    const shader = {
      uniforms: {},
      vertexShader: 'void main() {\n#include <begin_vertex>\n}',
      fragmentShader: '',
    };
    s.cel.customDepthMaterial!.onBeforeCompile(shader as never, undefined as never);
    expect(shader.vertexShader).toContain('md3AnimatedPosition(gl_VertexID)');
    expect(shader.vertexShader).not.toContain('#include <begin_vertex>');
    expect((shader.uniforms as Record<string, unknown>).md3FrameB).toBe(s.frame.md3FrameB);
    object.traverse((o) => {
      o.castShadow = true;
    });
    expect(s.outline!.castShadow).toBe(false);
    expect(new MD3Object(makeModel(2)).surfaces[0].cel.castShadow).toBe(false);
  });
});
