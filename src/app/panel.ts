/**
 * The viewer's settings panel (lil-gui): every control edits the page's settings (src/view/settings.ts) or
 * the viewer's playback state, and says whether the model must be rebuilt or only redrawn.
 */
import GUI from 'lil-gui';
import { ANIMATION_NAMES } from '../formats/animation.js';
import { MODE_EDGES } from '../three/outline.js';
import { SETTINGS, type Vec3 } from '../view/settings.js';
import type { Viewer } from './viewer.js';

export interface PanelActions {
  /** The settings changed: rebuild the model (`rebuild`) or only update the view. */
  changed(rebuild: boolean): void;
  save(): void;
  /** The visible outline as an SVG file. */
  saveSVG(): void;
  resetCamera(): void;
  open(): void;
}

/** Light direction as azimuth and elevation in degrees, and back. */
export function toAngles([x, y, z]: Vec3): { azimuth: number; elevation: number } {
  const length = Math.hypot(x, y, z) || 1;
  return {
    azimuth: Math.round((Math.atan2(x, z) * 180) / Math.PI),
    elevation: Math.round((Math.asin(y / length) * 180) / Math.PI),
  };
}

export function fromAngles(azimuth: number, elevation: number): Vec3 {
  const a = (azimuth * Math.PI) / 180;
  const e = (elevation * Math.PI) / 180;
  const r = (v: number) => Math.round(v * 1000) / 1000;
  return [r(Math.cos(e) * Math.sin(a)), r(Math.sin(e)), r(Math.cos(e) * Math.cos(a))];
}

const hex = (n: number) => `#${n.toString(16).padStart(6, '0')}`;

/** Builds the panel for the viewer's settings; `refresh()` re-reads them (after a load). */
export function createPanel(
  viewer: Viewer,
  actions: PanelActions,
  save: { scale: number; transparent: boolean },
  container?: HTMLElement,
) {
  // Its stylesheet comes with the page's (style.css): an injected <style> breaks a strict CSP.
  const gui = new GUI({
    title: 'md3-toon',
    injectStyles: false,
    ...(container ? { container } : {}),
  });
  gui.domElement.dataset.ui = 'panel';
  const p = viewer.params;
  const rebuild = () => actions.changed(true);
  const redraw = () => actions.changed(false);

  gui.add(actions, 'open').name('Open files…');
  gui.add(p, 'mode', SETTINGS.mode.choices).name('Mode').onChange(rebuild);

  const cel = gui.addFolder('Cel');
  cel
    .add(p, 'tones', 2, 8, 1)
    .name('Tones')
    .onChange(() => {
      p.thresholds = undefined;
      rebuild();
    });
  const thresholds = { text: p.thresholds?.join(', ') ?? '' };
  // Read as the URL and the element read them (count and range for the mode); an invalid text
  // keeps the thresholds there were.
  const setThresholds = (text: string) => {
    p.thresholds =
      text.trim() === '' ? undefined : (SETTINGS.thresholds.parse(text, p) ?? p.thresholds);
    rebuild();
  };
  cel.add(thresholds, 'text').name('Thresholds').onFinishChange(setThresholds);
  cel.add(p, 'shadingFactor', 0, 1, 0.01).name('Shading factor').onChange(rebuild);
  cel.add(p, 'shade', SETTINGS.shade.choices).name('dot(N, L) per').onChange(rebuild);
  cel.add(p, 'color', SETTINGS.color.choices).name('Colour').onChange(rebuild);
  cel.add(p, 'normals', SETTINGS.normals.choices).name('Normals').onChange(rebuild);

  const sketch = gui.addFolder('Sketch');
  sketch
    .add(p, 'buckets', 2, 8, 1)
    .name('Buckets')
    .onChange(() => {
      p.thresholds = undefined;
      p.strokes = undefined;
      rebuild();
    });
  sketch.add(p, 'sketchMethod', SETTINGS.sketchMethod.choices).name('Method').onChange(rebuild);
  sketch.add(p, 'mapping', SETTINGS.mapping.choices).name('Mapping').onChange(rebuild);
  sketch.add(p, 'strokeScale', 0.25, 8, 0.05).name('Stroke scale').onChange(rebuild);
  sketch.add(p, 'blend', 0, 0.5, 0.01).name('Blend band').onChange(rebuild);
  sketch.add(p, 'debug', SETTINGS.debug.choices).name('Show buckets').onChange(rebuild);

  const outline = gui.addFolder('Outline');
  outline
    .add(p, 'outline', SETTINGS.outline.choices)
    .name('Outline')
    .onChange(() => {
      syncEdges();
      for (const c of outline.controllers) c.updateDisplay();
      rebuild();
    });
  outline.add(p, 'outlineWidth', 0.5, 16, 0.5).name('Width (px)').onChange(rebuild);
  const lineColor = { value: hex(p.outlineColor) };
  outline
    .addColor(lineColor, 'value')
    .name('Colour')
    .onChange((v: string) => {
      p.outlineColor = Number.parseInt(v.slice(1), 16);
      rebuild();
    });
  outline.add(p, 'crease', 0, 180, 1).name('Crease angle').onChange(rebuild);
  // Each edge class on or off; `auto` (the mode's) until one is changed.
  const classes = SETTINGS.outlineEdges.choices;
  const edgeFlags = Object.fromEntries(classes.map((c) => [c, false])) as Record<string, boolean>;
  const syncEdges = () => {
    const mode = p.outline === 'none' ? [] : MODE_EDGES[p.outline];
    const on = p.outlineEdges === 'auto' ? mode : p.outlineEdges;
    for (const c of classes) edgeFlags[c] = (on as readonly string[]).includes(c);
  };
  syncEdges();
  for (const c of classes) {
    outline
      .add(edgeFlags, c)
      .name(`Ink ${c} edges`)
      .onChange(() => {
        p.outlineEdges = classes.filter((k) => edgeFlags[k]) as typeof p.outlineEdges;
        rebuild();
      });
  }
  outline.add(p, 'outlineStyle', SETTINGS.outlineStyle.choices).name('Style').onChange(rebuild);
  outline.add(p, 'outlineDepthRatio', 1, 8, 0.1).name('Near / far width').onChange(rebuild);
  outline.add(p, 'outlineLengthTaper', 0, 64, 1).name('Short-edge taper (px)').onChange(rebuild);
  outline
    .add(p, 'outlineColorFrom', SETTINGS.outlineColorFrom.choices)
    .name('Colour from')
    .onChange(rebuild);
  outline.add(p, 'outlineRampFactor', 0, 1, 0.05).name('Ramp factor').onChange(rebuild);
  outline.add(p, 'outlineSeed', 0, 999, 1).name('Pencil seed').onChange(rebuild);

  const light = gui.addFolder('Light');
  const angles = toAngles(p.light);
  const setLight = () => {
    viewer.setLight(fromAngles(angles.azimuth, angles.elevation));
    redraw();
  };
  light.add(angles, 'azimuth', -180, 180, 1).name('Azimuth').onChange(setLight);
  light.add(angles, 'elevation', -90, 90, 1).name('Elevation').onChange(setLight);
  light
    .add(p, 'lightSpace', SETTINGS.lightSpace.choices)
    .name('Follows camera as')
    .onChange(rebuild);

  const animation = gui.addFolder('Animation');
  const names = ['(default)', ...ANIMATION_NAMES];
  const anims = { legs: p.legsAnimation ?? '(default)', torso: p.torsoAnimation ?? '(default)' };
  animation
    .add(
      anims,
      'legs',
      names.filter((n) => !n.startsWith('TORSO_') && !n.startsWith('FLAG_')),
    )
    .name('Legs')
    .onChange((v: string) => {
      p.legsAnimation = v === '(default)' ? undefined : v;
      rebuild();
    });
  animation
    .add(
      anims,
      'torso',
      names.filter((n) => !n.startsWith('LEGS_') && !n.startsWith('FLAG_')),
    )
    .name('Torso')
    .onChange((v: string) => {
      p.torsoAnimation = v === '(default)' ? undefined : v;
      rebuild();
    });
  animation.add(viewer, 'playing').name('Play').listen().onChange(redraw);
  animation.add(viewer, 'speed', 0, 4, 0.05).name('Speed').onChange(redraw);
  animation.add(viewer, 'interpolate').name('Interpolate frames').onChange(redraw);
  animation
    .add(viewer, 'time', 0, 20000, 1)
    .name('Time (ms)')
    .listen()
    .onChange(() => {
      viewer.playing = false;
      redraw();
    });

  const model = gui.addFolder('Model');
  let skin = model.add(p, 'skin', [p.skin]).name('Skin').onChange(rebuild);
  model.add(p, 'lod', [0, 1, 2, 'auto']).name('LOD').onChange(rebuild);
  // The weapon setting (kept in the URL like the others): a new one builds the player again.
  const weapon = { path: p.weapon ?? '(none)' };
  const setWeapon = (v: string) => {
    p.weapon = v === '(none)' ? undefined : v;
    rebuild();
  };
  let weaponControl = model
    .add(weapon, 'path', ['(none)', ...(p.weapon ? [p.weapon] : [])])
    .name('Weapon')
    .onChange(setWeapon);
  const debug = () => {
    viewer.applyDebug();
    redraw();
  };
  model.add(viewer.debug, 'wireframe').name('Wireframe').onChange(debug);
  model.add(viewer.debug, 'tags').name('Show tags').onChange(debug);
  model.add(viewer.debug, 'bounds').name('Show bounds').onChange(debug);

  const view = gui.addFolder('View');
  // A transparent background (background=transparent) is shown as white until a colour is picked.
  const bg = { value: hex(p.background === 'transparent' ? 0xffffff : p.background) };
  view
    .addColor(bg, 'value')
    .name('Background')
    .onChange((v: string) => {
      p.background = Number.parseInt(v.slice(1), 16);
      viewer.applyView();
      redraw();
    });
  view.add(viewer.controls, 'autoRotate').name('Auto-rotate');
  view
    .add(p, 'fieldOfView', 10, 100, 1)
    .name('Field of view')
    .onChange(() => {
      viewer.applyView();
      redraw();
    });
  view.add(actions, 'resetCamera').name('Reset camera (R)');
  view.add(save, 'scale', [1, 2, 4]).name('PNG size ×');
  view.add(save, 'transparent').name('PNG transparent');
  view.add(actions, 'save').name('Save PNG');
  view.add(actions, 'saveSVG').name('Save SVG (outline)');

  for (const folder of [cel, sketch, outline, light, animation, model, view]) folder.close();
  // On a phone the panel starts folded to its title bar, over the top of the view.
  if (window.innerWidth < 700) gui.close();

  return {
    gui,
    /** Re-reads the settings and offers the shown player's skins. */
    /** The light's angles from the settings (after the light was dragged in the view). */
    syncLight(): void {
      Object.assign(angles, toAngles(p.light));
      for (const c of light.controllers) c.updateDisplay();
    },
    refresh(skins: string[] = [p.skin], models: string[] = []): void {
      weapon.path = p.weapon ?? '(none)';
      const held = p.weapon && !models.includes(p.weapon) ? [p.weapon] : [];
      weaponControl = weaponControl
        .options(['(none)', ...models, ...held])
        .name('Weapon')
        .onChange(setWeapon);
      skin = skin
        .options(skins.length > 0 ? skins : [p.skin])
        .name('Skin')
        .onChange(rebuild);
      for (const c of gui.controllersRecursive()) c.updateDisplay();
    },
  };
}
