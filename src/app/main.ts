/**
 * The viewer page: starts on the bundled sample (an ordinary player folder); drop files, folders or a .pk3 anywhere (or use
 * Open files…) to see them; the panel tunes every setting live; the settings live in the URL
 * hash (a link reproduces the view) and in localStorage (a visit resumes the last one).
 */
import { Box3, type DataArrayTexture, Vector3 } from 'three';
import { defaultPick } from '../formats/catalogue.js';
import { messageOf } from '../formats/error.js';
import { positionsToYUp } from '../formats/md3/coords.js';
import { parseMD3 } from '../formats/md3/read.js';
import { type VFSFile, VirtualFS } from '../formats/vfs.js';
import { ContentCache } from '../three/content.js';
import { createSketchTexture } from '../three/sketch-texture.js';
import { decodeImage } from '../three/textures.js';
import { fetchBytes, loadFromURL } from '../view/remote.js';
import { parseSettings, type Settings, serializeSettings } from '../view/settings.js';
import { filesFromDrop, filesFromList, onReadProgress } from './drop.js';
import { createPanel, fromAngles, toAngles } from './panel.js';
import { type Source, Viewer } from './viewer.js';

/** What the page shows when the URL names nothing: a player folder, walking and waving. */
const SAMPLE = {
  url: `${import.meta.env.BASE_URL}models/players/toonbot/`,
  settings: { legsAnimation: 'LEGS_WALK', torsoAnimation: 'TORSO_GESTURE' },
} as const satisfies { url: string; settings: Partial<Settings> };
const STORAGE_KEY = 'md3-toon settings';

/**
 * The settings: the URL query, then the hash (a shared link), else the last visit's. Invalid
 * values warn and keep their defaults.
 */
function initialParams(): Settings {
  const query = new URLSearchParams(window.location.search);
  const hash = new URLSearchParams(window.location.hash.slice(1));
  const stored = hash.size === 0 && query.size === 0 ? localStorage.getItem(STORAGE_KEY) : null;
  const merged = new URLSearchParams(stored ?? '');
  for (const [k, v] of query) merged.set(k, v);
  for (const [k, v] of hash) merged.set(k, v);
  return parseSettings(merged);
}

const params = initialParams();
const canvas = document.querySelector<HTMLCanvasElement>('#view')!;
const status = document.querySelector<HTMLParagraphElement>('#status')!;
const info = document.querySelector<HTMLElement>('#info')!;
const catalogueBox = document.querySelector<HTMLElement>('#catalogue')!;
const dropOverlay = document.querySelector<HTMLElement>('#drop')!;
const picker = document.querySelector<HTMLInputElement>('#picker')!;
const progress = document.querySelector<HTMLProgressElement>('#progress')!;

function setStatus(text: string, state: 'loading' | 'ready' | 'error'): void {
  status.textContent = text;
  status.dataset.state = state;
  document.body.dataset.status = state;
}

const viewer = new Viewer(canvas, params);
const save = { scale: 1, transparent: false };

/** Puts the settings in the hash and localStorage (not the one-shot ones of md3-toon render). */
function remember(): void {
  const text = serializeSettings(params);
  history.replaceState(
    null,
    '',
    `${window.location.pathname}${window.location.search}${text ? `#${text}` : ''}`,
  );
  try {
    localStorage.setItem(STORAGE_KEY, text);
  } catch {
    // Private windows may refuse storage: the hash still holds the settings.
  }
}

let rebuilding: Promise<void> = Promise.resolve();
/** Rebuilds for new settings, one rebuild at a time; a failure keeps the previous model. */
function changed(rebuild: boolean): void {
  remember();
  if (!rebuild) return;
  rebuilding = rebuilding.then(async () => {
    try {
      await viewer.rebuild();
      showInfo();
    } catch (error) {
      setStatus(messageOf(error), 'error');
    }
  });
}

const panel = params.render
  ? undefined
  : createPanel(
      viewer,
      {
        changed,
        save: () => void savePNG(),
        resetCamera: () => viewer.frame(),
        open: () => picker.click(),
      },
      save,
    );

/** The counts, the diagnostics and the missing textures of what is shown. */
function showInfo(): void {
  const shown = viewer.shown;
  if (!shown) return;
  const n = viewer.info();
  const diagnostics = shown.diagnostics;
  info.replaceChildren();
  const line = document.createElement('p');
  line.textContent =
    `${shown.label}: ${n.surfaces} surfaces, ${n.vertices} vertices, ${n.triangles} triangles, ` +
    `${n.frames} frames · ${viewer.renderer.info.render.calls} draw calls · ` +
    `${viewer.frameMs.toFixed(1)} ms/frame`;
  info.append(line);
  if (diagnostics.length > 0) {
    const details = document.createElement('details');
    const summary = document.createElement('summary');
    const missing = diagnostics.filter((d) => d.code === 'MISSING_IMAGE' || d.code === 'NO_SHADER');
    summary.textContent = `${diagnostics.length} diagnostics (${missing.length} missing textures)`;
    const list = document.createElement('ul');
    for (const d of diagnostics) {
      const item = document.createElement('li');
      item.textContent = d.message;
      item.dataset.code = d.code;
      list.append(item);
    }
    details.append(summary, list);
    info.append(details);
  }
}

/** Shows a source; on failure, says why and keeps what was shown. */
async function show(source: Source, label: string): Promise<boolean> {
  setStatus(`Loading ${label}…`, 'loading');
  try {
    await viewer.show(source);
    setStatus(`${viewer.shown?.label ?? label}: ready`, 'ready');
    const player = viewer.shown?.player;
    panel?.refresh(
      player ? player.info.skins.map((s) => s.name) : undefined,
      viewer.catalogue()?.models.map((m) => m.path) ?? [],
    );
    showInfo();
    return true;
  } catch (error) {
    setStatus(`${label}: ${messageOf(error)}`, 'error');
    return false;
  }
}

/** The content's players and models as buttons, when it holds more than one thing. */
function showCatalogue(content: ContentCache, label: string): void {
  const cat = viewer.catalogue();
  catalogueBox.replaceChildren();
  catalogueBox.hidden = true;
  // md3-toon render wants the picture alone.
  if (params.render || !cat || cat.players.length + cat.models.length < 2) return;
  const heading = document.createElement('h2');
  heading.textContent = label;
  const list = document.createElement('ul');
  for (const player of cat.players) {
    const item = document.createElement('li');
    const button = document.createElement('button');
    button.type = 'button';
    button.textContent = `${player.name} (${player.skins.map((s) => s.name).join(', ')})`;
    button.dataset.player = player.name;
    const icon = player.skins[0]?.icon;
    if (icon) void addIcon(content, icon, button);
    button.addEventListener('click', () => {
      params.player = player.name;
      params.skin = player.skins[0]?.name ?? 'default';
      remember();
      void show({ kind: 'content', content, label, player: player.name }, player.name);
    });
    item.append(button);
    list.append(item);
  }
  for (const model of cat.models) {
    const item = document.createElement('li');
    const button = document.createElement('button');
    button.type = 'button';
    button.textContent = model.path;
    button.dataset.model = model.path;
    button.addEventListener('click', () => {
      void show({ kind: 'content', content, label, model: model.path }, model.path);
    });
    item.append(button);
    list.append(item);
  }
  catalogueBox.append(heading, list);
  catalogueBox.hidden = false;
}

/** Dropped images as sketch mode's stroke textures, one bucket each (sorted by name). */
async function openStrokes(files: VFSFile[]): Promise<void> {
  setStatus(`Loading ${files.length} stroke images…`, 'loading');
  try {
    const sorted = [...files].sort((a, b) => (a.path < b.path ? -1 : 1));
    viewer.setStrokes(await strokeTexture(sorted), sorted.length);
    params.mode = 'sketch';
    params.buckets = sorted.length;
    params.thresholds = undefined;
    for (const c of panel?.gui.controllersRecursive() ?? []) c.updateDisplay();
    await viewer.rebuild();
    setStatus(`sketch strokes: ${sorted.map((f) => f.path).join(', ')}`, 'ready');
  } catch (error) {
    setStatus(`stroke images: ${messageOf(error)}`, 'error');
  }
}

/** The player's icon (icon_default.tga) before its name, 24 px. */
async function addIcon(content: ContentCache, path: string, button: HTMLElement): Promise<void> {
  try {
    const { texture } = await content.image(path);
    const { data, width, height } = texture.image as ImageData;
    const full = document.createElement('canvas');
    full.width = width;
    full.height = height;
    full
      .getContext('2d')
      ?.putImageData(new ImageData(new Uint8ClampedArray(data), width, height), 0, 0);
    const img = document.createElement('img');
    img.src = full.toDataURL();
    img.alt = '';
    img.width = 24;
    img.height = 24;
    button.prepend(img);
  } catch {
    // No icon: the name alone.
  }
}

/**
 * What the user gave: one .md3 is shown bare; anything else (a player's files, folders, pk3s)
 * becomes content, and its first player (or model) is shown.
 */
async function open(files: VFSFile[], label: string): Promise<void> {
  if (files.length === 0) return;
  // Only images, 2 to 8 of them: the user's own stroke textures, darkest first by file name.
  if (
    files.length >= 2 &&
    files.length <= 8 &&
    files.every((f) => /\.(png|jpe?g|tga)$/i.test(f.path))
  ) {
    await openStrokes(files);
    return;
  }
  const models = files.filter((f) => /\.md3$/i.test(f.path));
  if (files.length === 1 && models.length === 1) {
    setStatus(`Loading ${label}…`, 'loading');
    try {
      const bytes = await files[0].read!();
      const model = parseMD3(bytes);
      await show({ kind: 'model', model, label }, label);
    } catch (error) {
      setStatus(`${label}: ${messageOf(error)}`, 'error');
    }
    return;
  }
  const vfs = new VirtualFS();
  const result = await vfs.addFiles(await withProgress(files), label);
  if (
    result.problems.length > 0 &&
    result.archives.length === result.problems.length &&
    result.files === 0
  ) {
    setStatus(
      `${label}: ${result.problems.map((p) => `${p.source}: ${p.error.message}`).join('; ')}`,
      'error',
    );
    return;
  }
  const content = new ContentCache(vfs);
  const pick = defaultPick(content.catalogue());
  if (!pick) {
    setStatus(`${label}: no MD3 models in it`, 'error');
    return;
  }
  const ok = await show({ kind: 'content', content, label, ...pick }, label);
  if (ok) showCatalogue(content, label);
}

/** Reads pk3s up front (their central directory is needed at once) with a progress bar. */
async function withProgress(files: VFSFile[]): Promise<VFSFile[]> {
  const big = files.filter((f) => /\.pk3$/i.test(f.path) && f.read);
  if (big.length === 0) return files;
  const loaded = new Map<string, [number, number]>();
  progress.hidden = false;
  progress.value = 0;
  onReadProgress((path, done, total) => {
    loaded.set(path, [done, total]);
    let a = 0;
    let b = 0;
    for (const [d, t] of loaded.values()) {
      a += d;
      b += t;
    }
    progress.value = b > 0 ? a / b : 0;
    setStatus(`Reading ${path}: ${Math.round((100 * done) / total)}%`, 'loading');
  });
  try {
    return await Promise.all(
      files.map(async (f) =>
        /\.pk3$/i.test(f.path) && f.read ? { path: f.path, bytes: await f.read() } : f,
      ),
    );
  } finally {
    onReadProgress(undefined);
    progress.hidden = true;
  }
}

async function savePNG(): Promise<void> {
  const c = viewer.renderer.domElement;
  const blob = await viewer.snapshot(c.width * save.scale, c.height * save.scale, save.transparent);
  const link = document.createElement('a');
  link.href = URL.createObjectURL(blob);
  const name = (viewer.shown?.label ?? 'md3-toon')
    .replace(/[^\w.-]+/g, '_')
    .replace(/^_+|_+$/g, '');
  link.download = `${name || 'md3-toon'}.png`;
  link.click();
  setTimeout(() => URL.revokeObjectURL(link.href), 1000);
}

// Drag and drop anywhere on the page.
let dragDepth = 0;
window.addEventListener('dragenter', (e) => {
  e.preventDefault();
  dragDepth++;
  dropOverlay.hidden = false;
});
window.addEventListener('dragover', (e) => e.preventDefault());
window.addEventListener('dragleave', () => {
  dragDepth = Math.max(0, dragDepth - 1);
  if (dragDepth === 0) dropOverlay.hidden = true;
});
window.addEventListener('drop', (e) => {
  e.preventDefault();
  dragDepth = 0;
  dropOverlay.hidden = true;
  if (!e.dataTransfer) return;
  void filesFromDrop(e.dataTransfer).then((files) =>
    open(files, files.length === 1 ? files[0].path : `${files.length} files`),
  );
});
picker.addEventListener('change', () => {
  const files = filesFromList(picker.files);
  void open(files, files.length === 1 ? files[0].path : `${files.length} files`);
  picker.value = '';
});

// Shift-drag in the view moves the light (azimuth, elevation); plain drags orbit as usual.
let lightDrag: { x: number; y: number } | undefined;
canvas.addEventListener('pointerdown', (e) => {
  if (!e.shiftKey) return;
  lightDrag = { x: e.clientX, y: e.clientY };
  viewer.controls.enabled = false;
  canvas.setPointerCapture(e.pointerId);
});
canvas.addEventListener('pointermove', (e) => {
  if (!lightDrag) return;
  const { azimuth, elevation } = toAngles(params.light);
  const az = azimuth + (e.clientX - lightDrag.x) * 0.5;
  const el = Math.max(-89, Math.min(89, elevation - (e.clientY - lightDrag.y) * 0.5));
  lightDrag = { x: e.clientX, y: e.clientY };
  viewer.setLight(fromAngles(((az + 540) % 360) - 180, el));
  panel?.syncLight();
});
canvas.addEventListener('pointerup', () => {
  if (!lightDrag) return;
  lightDrag = undefined;
  viewer.controls.enabled = true;
  remember();
});

const MODE_KEYS: Record<string, Settings['mode']> = {
  '1': 'cel',
  '2': 'sketch',
  '3': 'plain',
  '4': 'normals',
};

// Keyboard: space play/pause, arrows step, 1-4 modes, R reset the camera.
window.addEventListener('keydown', (e) => {
  if (e.target instanceof HTMLInputElement || e.target instanceof HTMLSelectElement) return;
  if (e.key === ' ') {
    viewer.playing = !viewer.playing;
    e.preventDefault();
  } else if (e.key === 'ArrowRight' || e.key === 'ArrowLeft') {
    viewer.playing = false;
    viewer.time = Math.max(0, viewer.time + (e.key === 'ArrowRight' ? 50 : -50));
  } else if (e.key in MODE_KEYS) {
    params.mode = MODE_KEYS[e.key];
    for (const c of panel?.gui.controllersRecursive() ?? []) c.updateDisplay();
    changed(true);
  } else if (e.key === 'r' || e.key === 'R') {
    viewer.frame();
  }
});

/** `strokes=`: the user's own stroke images, decoded like any texture, one layer each. */
async function loadStrokes(urls: string[]): Promise<DataArrayTexture> {
  return strokeTexture(urls.map((url) => ({ path: url, read: () => fetchBytes(url) })));
}

/** Stroke images, in the given order (darkest first), as one texture array layer each. */
async function strokeTexture(files: VFSFile[]): Promise<DataArrayTexture> {
  const images = await Promise.all(files.map(async (f) => decodeImage(await f.read!(), f.path)));
  return createSketchTexture(images, 256);
}

/**
 * `model=`: a .md3, a .pk3 or a folder listing on this site; or the sample's folder, with the
 * settings it asks for.
 */
async function startFromURL(url: string, settings?: Partial<Settings>): Promise<void> {
  if (/\.md3$/i.test(url)) {
    const model = parseMD3(await fetchBytes(url), { file: url });
    // A bare model from a URL holds a frame (0 unless frame= says), framed on its bounds.
    params.frame ??= 0;
    await viewer.show({ kind: 'model', model, label: url }, false);
    const { min, max } = model.frames[Math.min(Math.floor(params.frame), model.frames.length - 1)];
    viewer.frame(new Box3().setFromArray(positionsToYUp(new Float32Array([...min, ...max]))));
    return;
  }
  // A .pk3 or a player folder (listed as JSON, or read file by file).
  const { source } = await loadFromURL(url, {
    skin: params.skin,
    // The sample is served as plain files: no request for a listing it cannot answer.
    listing: settings ? 'fallback' : 'first',
    onProgress: (fraction) => {
      progress.hidden = fraction >= 1;
      progress.value = fraction;
    },
  });
  const content = source.content;
  const player = params.player ?? source.player;
  if (player === undefined) throw new Error(`${url}: no player models in it`);
  await viewer.show({
    ...source,
    label: url,
    player,
    ...(settings ? { settings } : {}),
  });
  showCatalogue(content, url);
}

async function start(): Promise<void> {
  if (params.render) {
    status.hidden = true;
    info.hidden = true;
  }
  setStatus(params.model ? `Loading ${params.model}…` : 'Loading the sample model…', 'loading');
  try {
    if (params.mode === 'sketch' && params.strokes) {
      viewer.setStrokes(await loadStrokes(params.strokes), params.buckets);
    }
    if (params.model !== undefined) await startFromURL(params.model);
    else await startFromURL(SAMPLE.url, SAMPLE.settings);
    const shown = viewer.shown;
    setStatus(
      shown?.player
        ? `${shown.label}: 3 parts, ${viewer.info().surfaces} surfaces, ${shown.diagnostics.length} diagnostics`
        : `${shown?.objects[0]?.model.name || params.model}: ${viewer.info().surfaces} surfaces, ${viewer.info().frames} frames`,
      'ready',
    );
    panel?.refresh(shown?.player ? shown.player.info.skins.map((s) => s.name) : undefined);
    showInfo();
  } catch (error) {
    setStatus(messageOf(error), 'error');
  }
  let lastInfo = 0;
  viewer.renderer.setAnimationLoop((now) => {
    viewer.update(paused ?? now);
    viewer.controls.update();
    viewer.render();
    if (now - lastInfo > 1000 && !params.render) {
      lastInfo = now;
      showInfo();
    }
  });
}

/** Animation time frozen at `ms` (tests and screenshots), or running again with undefined. */
let paused: number | undefined;
function pause(ms: number | undefined): void {
  paused = ms;
  viewer.playing = ms === undefined;
  if (ms !== undefined) viewer.time = ms;
}

/** Where a point of a surface's bounding box lands on screen, in CSS pixels. */
function project(name: string, fx = 0.5, fy = 0.5, fz = 0.5): { x: number; y: number } | undefined {
  const object = viewer.scene.getObjectByName(name);
  if (!object) return undefined;
  const box = new Box3().setFromObject(object);
  const p = new Vector3(fx, fy, fz)
    .multiply(box.getSize(new Vector3()))
    .add(box.min)
    .project(viewer.camera);
  return { x: ((p.x + 1) / 2) * canvas.clientWidth, y: ((1 - p.y) / 2) * canvas.clientHeight };
}

declare global {
  interface Window {
    md3toon?: {
      renderer: Viewer['renderer'];
      viewer: Viewer;
      project: typeof project;
      render: () => void;
      pause: typeof pause;
      /** The settings (after validation), live. */
      params: Settings;
      snapshot: Viewer['snapshot'];
    };
  }
}
window.md3toon = {
  renderer: viewer.renderer,
  viewer,
  project,
  render: () => viewer.render(),
  pause,
  params,
  snapshot: (w, h, t) => viewer.snapshot(w, h, t),
};
window.addEventListener('resize', () => viewer.render());
void start();
