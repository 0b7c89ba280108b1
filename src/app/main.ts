/**
 * The viewer page, wired: the settings (persist.ts), the view (viewer.ts over the shared stage),
 * the panel, the overlay, the page's input, and what to load. It starts on the bundled sample (an
 * ordinary player folder); drop files, folders or a .pk3 anywhere (or use Open files…) to see
 * them; the panel tunes every setting live; the settings live in the URL hash (a link reproduces
 * the view) and in localStorage (a visit resumes the last one).
 */
import { Box3, Vector3 } from 'three';
import { ContentBudget } from '../formats/budget.js';
import { defaultPick } from '../formats/catalogue.js';
import { messageOf } from '../formats/error.js';
import { positionsToYUp } from '../formats/md3/coords.js';
import { parseMD3 } from '../formats/md3/read.js';
import { type VFSFile, VirtualFS } from '../formats/vfs.js';
import { ContentCache } from '../three/content.js';
import { renderOutlinePass } from '../three/outline-svg.js';
import { type DrawnPixels, readDrawnPixels, topDown } from '../three/readback.js';
import { sourcesToTry } from '../view/first.js';
import type {
  FramingRequest,
  NextPick,
  PickRequest,
  PickShown,
  PictureRequest,
  SheetPicture,
  SheetRequest,
  Timing,
  ViewRequest,
} from '../view/page-hooks.js';
import { fetchBytes, loadFromURL } from '../view/remote.js';
import { budgetOf, type Settings } from '../view/settings.js';
import { loadStrokes, strokeTexture } from '../view/strokes.js';
import { base64 } from './base64.js';
import { onReadProgress } from './drop.js';
import { listenForFiles, listenForKeys, listenForLightDrag } from './input.js';
import { type Choice, Overlay } from './overlay.js';
import { createPanel } from './panel.js';
import { initialSettings, remember as rememberSettings } from './persist.js';
import type { PngAnswer, PngJob } from './png-worker.js';
import { sharedFetch } from './shared-fetch.js';
import { type Source, Viewer } from './viewer.js';
import { drawnCoverage, pixelCoverage, sheet, showView, timing } from './views.js';

/** What the page shows when the URL names nothing: a player folder, walking and waving. */
const SAMPLE = {
  url: `${import.meta.env.BASE_URL}models/players/toonbot/`,
  settings: { legsAnimation: 'LEGS_WALK', torsoAnimation: 'TORSO_GESTURE' },
} as const satisfies { url: string; settings: Partial<Settings> };

const params = initialSettings();
const canvas = document.querySelector<HTMLCanvasElement>('#view')!;
const picker = document.querySelector<HTMLInputElement>('#picker')!;
const progress = document.querySelector<HTMLProgressElement>('#progress')!;
const overlay = new Overlay({
  status: document.querySelector<HTMLElement>('#status')!,
  info: document.querySelector<HTMLElement>('#info')!,
  catalogue: document.querySelector<HTMLElement>('#catalogue')!,
});
const setStatus = (text: string, state: 'loading' | 'ready' | 'error') =>
  overlay.status(text, state);
const showInfo = () => overlay.info(viewer);
const remember = () => rememberSettings(params);

const viewer = new Viewer(canvas, params);
const save = { scale: 1, transparent: false };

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
        saveSVG: () => void saveSVG(),
        resetCamera: () => viewer.frame(),
        open: () => picker.click(),
      },
      save,
    );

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

/** The content's catalogue (not in md3-toon render's picture); a click shows what it names. */
function showCatalogue(content: ContentCache, label: string): void {
  if (params.render) return;
  overlay.catalogue(viewer, content, label, (choice: Choice) => {
    if ('player' in choice) {
      params.player = choice.player.name;
      params.skin = choice.player.skins[0]?.name ?? 'default';
      remember();
      void show({ kind: 'content', content, label, player: params.player }, params.player);
    } else {
      void show({ kind: 'content', content, label, model: choice.model }, choice.model);
    }
  });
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
      new ContentBudget(budgetOf(params)).checkFile(bytes.length, label);
      const model = parseMD3(bytes, { file: label, largeModels: params.largeModels });
      await show({ kind: 'model', model, label }, label);
    } catch (error) {
      setStatus(`${label}: ${messageOf(error)}`, 'error');
    }
    return;
  }
  const vfs = new VirtualFS({ budget: new ContentBudget(budgetOf(params)) });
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
  if (!defaultPick(content.catalogue())) {
    // A broken pk3 says why, rather than that the rest holds no model.
    const why = result.problems.map((p) => `${p.source}: ${p.error.message}`).join('; ');
    setStatus(`${label}: no MD3 models in it${why ? ` (${why})` : ''}`, 'error');
    return;
  }
  // The catalogue lists everything, whether or not the first pick loads.
  await showFirst(content, label);
  showCatalogue(content, label);
}

/**
 * The content's first player that loads (with a skin it has), else its first model: what
 * failed stays in the status line only if nothing loads.
 */
async function showFirst(content: ContentCache, label: string): Promise<boolean> {
  for (const candidate of sourcesToTry({ kind: 'content', content, label }, params.skin)) {
    if (await show(candidate, label)) return true;
  }
  return false;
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
  download(
    await viewer.snapshot(c.width * save.scale, c.height * save.scale, save.transparent),
    'png',
  );
}

async function saveSVG(): Promise<void> {
  download(new Blob([(await viewer.svg()).svg], { type: 'image/svg+xml' }), 'svg');
}

function download(blob: Blob, extension: string): void {
  const link = document.createElement('a');
  link.href = URL.createObjectURL(blob);
  const name = (viewer.shown?.label ?? 'md3-toon')
    .replace(/[^\w.-]+/g, '_')
    .replace(/^_+|_+$/g, '');
  link.download = `${name || 'md3-toon'}.${extension}`;
  link.click();
  setTimeout(() => URL.revokeObjectURL(link.href), 1000);
}

listenForFiles(document.querySelector<HTMLElement>('#drop')!, picker, (files, label) => {
  void open(files, label);
});
listenForLightDrag(viewer, { moved: () => panel?.syncLight(), done: remember });
listenForKeys(viewer, (mode) => {
  params.mode = mode;
  for (const c of panel?.gui.controllersRecursive() ?? []) c.updateDisplay();
  changed(true);
});

/** True once a batch asked for its picks' reads to go aside ({@link PictureRequest.readAside}). */
let readAside = false;
/** The content's fetch on a still picture's page: the page's own, or the shared worker's. */
const contentFetch = ((input: RequestInfo | URL, init?: RequestInit) =>
  (readAside ? sharedFetch : fetch)(input, init)) as typeof fetch;

/**
 * `model=`: a .md3, a .pk3 (`x.pk3#path/in/archive.md3` a model of it) or a folder listing on
 * this site; or the sample's folder, with the settings it asks for.
 */
async function startFromURL(url: string, settings?: Partial<Settings>): Promise<void> {
  // A bare model by the URL's path: what follows `#` names a file inside an archive.
  if (/\.md3$/i.test(url.split('#')[0] ?? '')) {
    const budget = new ContentBudget(budgetOf(params));
    const bytes = await fetchBytes(url, { budget });
    budget.checkFile(bytes.length, url);
    const model = parseMD3(bytes, { file: url, largeModels: params.largeModels });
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
    // A still picture's page: its reads go aside once a batch asks (PictureRequest.readAside).
    ...(params.render ? { fetch: contentFetch } : {}),
    // The sample is served as plain files: no request for a listing it cannot answer.
    listing: settings ? 'fallback' : 'first',
    budget: budgetOf(params),
    onProgress: (fraction) => {
      progress.hidden = fraction >= 1;
      progress.value = fraction;
    },
  });
  // What the URL names (or the content's defaultPick: its first player, else its first model),
  // unless player= asks for another player.
  const { model, ...rest } = source;
  const pick = params.player !== undefined ? { ...rest, player: params.player } : source;
  await viewer.show({ ...pick, label: url, ...(settings ? { settings } : {}) });
  showCatalogue(source.content, url);
}

async function start(): Promise<void> {
  if (params.render) overlay.hide();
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
      /** Draws what is shown and says how much of the picture it covers ({@link drawnCoverage}). */
      coverage: () => number;
      pause: typeof pause;
      /** The settings (after validation), live. */
      params: Settings;
      snapshot: Viewer['snapshot'];
      /** The visible outline as SVG (see Viewer.svg). */
      svg: Viewer['svg'];
      /** The outline alone, drawn as on screen: RGBA rows bottom to top (tests, the CLI). */
      outlinePixels: () => { base64: string; width: number; height: number };
      /** Another player or model of the content shown, without reloading (the CLI's batches). */
      showPick: typeof showPick;
      /**
       * What is shown, drawn as a still picture (the CLI's first of a content): may be asked for
       * as soon as the page has loaded, and waits for what the page loads (rejects with its error).
       */
      picture: typeof picture;
      /** One view of what is shown, drawn in place (the CLI's --icon). */
      showView: (view: ViewRequest, framing?: FramingRequest & { fit?: ViewRequest[] }) => void;
      /** Many views of what is shown in one sheet (the CLI's --turntable and --animation). */
      sheet: (request: SheetRequest) => Promise<SheetPicture>;
      /** How the shown model's poses are timed (an animation's row of animation.cfg). */
      timing: (animation?: string) => Timing;
    };
  }
}
/**
 * Shows another player (with `skin`) or model of the content on screen, framed as on load, at
 * `frame` (a model's at 0 unless given), and draws it: {@link picture}. The pick the picture
 * before drew ahead ({@link PictureRequest.drawNext}) is that drawing.
 * @throws when nothing from content is shown, or the pick does not load
 */
async function showPick(pick: PickRequest): Promise<PickShown> {
  const early = await settledAhead(pickKey(pick));
  return taken(early ?? (await showAndDraw(pick)), pick);
}

/**
 * The drawing made ahead when it is of the pick `key` names, else undefined (one of another pick
 * is let go of). Waited for whichever pick it is: a show in flight is never raced by another.
 */
async function settledAhead(key?: string): Promise<Drawing | undefined> {
  const drawnAhead = ahead;
  ahead = undefined;
  const early = await drawnAhead?.drawing.catch(() => undefined);
  if (early && drawnAhead?.key === key) return early;
  // Its read-back, never taken, may still fail (a context lost): nothing waits on it.
  early?.pixels.catch(() => {});
  return undefined;
}

/** What tells picks apart for {@link showPick}: the fields of a {@link NextPick}. */
function pickKey(pick: NextPick): string {
  const { player, model, skin, frame } = pick;
  return JSON.stringify([player, model, skin ?? 'default', frame]);
}

/** Shows `pick` and draws it. */
async function showAndDraw(pick: NextPick): Promise<Drawing> {
  const source = pickSource(pick);
  params.skin = pick.skin ?? 'default';
  params.frame = pick.frame ?? (pick.model !== undefined ? 0 : undefined);
  await viewer.show(source);
  return draw();
}

/**
 * The pick a picture's caller asks for next, shown and drawn while that picture is encoded and
 * taken ({@link PictureRequest.drawNext}); undefined when none is.
 */
let ahead: { key: string; drawing: Promise<Drawing> } | undefined;

/** One drawing of what is shown: what it showed, taken when it was drawn, and its pixels. */
interface Drawing {
  diagnostics: PickShown['diagnostics'];
  view: PickShown['view'];
  pixels: Promise<DrawnPixels>;
}

/** Stops the page's frames and draws what is shown once; its pixels are read back meanwhile. */
function draw(): Drawing {
  viewer.renderer.setAnimationLoop(null);
  viewer.render();
  return {
    // Asked for in the task that drew: the drawing buffer is cleared once the page is composited.
    pixels: readDrawnPixels(viewer.renderer),
    diagnostics: (viewer.shown?.diagnostics ?? []).map((d) => ({
      code: d.code,
      message: d.message,
    })),
    view: viewRect(),
  };
}

/**
 * The pick (a player or a model) of the content shown, as a source to show or prepare.
 * @throws when what is shown is not from content
 */
function pickSource(pick: NextPick): Extract<Source, { kind: 'content' }> {
  const source = viewer.source;
  if (source?.kind !== 'content') throw new Error('no content is shown');
  const label = pick.player ?? pick.model ?? source.label;
  const { content, release } = source;
  const next = { kind: 'content' as const, content, label, ...(release ? { release } : {}) };
  return pick.model !== undefined
    ? { ...next, model: pick.model }
    : { ...next, player: pick.player };
}

/**
 * Stops the page's frames and draws what is shown once, as a still picture: its diagnostics'
 * codes and messages, how much of the picture it covers, where the view is, and the PNG when
 * asked. While the GPU draws it, `request.next` (the picks of the content asked for next) are
 * built, for the showPicks of them that follow.
 */
async function picture(request: PictureRequest): Promise<PickShown> {
  // Asked for as soon as the page has loaded (the CLI): what it loads is shown first, and the
  // picks asked for next start building while the GPU draws it.
  await started;
  if (document.body.dataset.status === 'error') {
    throw new Error(document.querySelector('#status')?.textContent || 'the page failed');
  }
  // What is shown once a pick drawn ahead is: drawn again, as asked.
  await settledAhead();
  return taken(draw(), request);
}

/**
 * What `request` asks of a drawing: `next` prepared (and the first of them drawn, where asked),
 * then the drawing's coverage, and its PNG when asked.
 */
async function taken(drawing: Drawing, request: PictureRequest): Promise<PickShown> {
  if (request.readAside) readAside = true;
  const next = request.next ?? [];
  viewer.prepare(
    ...next.map((pick) => ({
      source: pickSource(pick),
      settings: { skin: pick.skin ?? 'default' },
    })),
  );
  const pixels = await drawing.pixels;
  // Once this picture is back from the GPU: the next one is drawn while this one is encoded
  // and taken.
  const [first] = next;
  if (request.drawNext && first) {
    const drawn = showAndDraw(first);
    // A pick that does not load is shown again by its showPick, which says why.
    drawn.catch(() => {});
    ahead = { key: pickKey(first), drawing: drawn };
  }
  const shown: PickShown = {
    diagnostics: drawing.diagnostics,
    coverage: pixelCoverage(pixels),
    view: drawing.view,
  };
  if (request.png) shown.png = await pngOf(pixels);
  return shown;
}

/** The PNG encoder's worker (png-worker.ts), started with the first picture asked for as PNG. */
let encoder: Worker | undefined;
/** Pictures sent to it, by id, waiting for its answer. */
const encoding = new Map<number, { resolve(png: string): void; reject(error: Error): void }>();
let lastJob = 0;

/**
 * Drawn pixels as a PNG, base64: encoded by the browser's own encoder (OffscreenCanvas
 * convertToBlob, the bytes a canvas's toBlob gives) on a worker thread, while this one builds
 * the next pick.
 */
function pngOf(drawn: DrawnPixels): Promise<string> {
  const worker = startEncoder();
  const id = ++lastJob;
  const pixels = topDown(drawn);
  const job: PngJob = { id, pixels, width: drawn.width, height: drawn.height };
  const done = new Promise<string>((resolve, reject) => encoding.set(id, { resolve, reject }));
  worker.postMessage(job, [pixels.buffer]);
  return done;
}

/** The PNG encoder's worker, started now if it is not running. */
function startEncoder(): Worker {
  if (!encoder) {
    const worker = new Worker(new URL('./png-worker.ts', import.meta.url), { type: 'module' });
    worker.addEventListener('message', (event: MessageEvent<PngAnswer>) => {
      const answer = event.data;
      const job = encoding.get(answer.id);
      encoding.delete(answer.id);
      if ('png' in answer) job?.resolve(answer.png);
      else job?.reject(new Error(`the picture could not be encoded: ${answer.error}`));
    });
    worker.addEventListener('error', (event) => {
      // A worker that does not start (a policy that refuses it): every picture waiting fails.
      for (const job of encoding.values()) {
        job.reject(new Error(`the PNG encoder did not start: ${event.message || 'refused'}`));
      }
      encoding.clear();
      encoder = undefined;
    });
    encoder = worker;
  }
  return encoder;
}

/** The view's rectangle on the page, CSS pixels. */
function viewRect(): PickShown['view'] {
  const r = viewer.renderer.domElement.getBoundingClientRect();
  return { x: r.x, y: r.y, width: r.width, height: r.height };
}

window.md3toon = {
  showPick,
  picture,
  showView: (view, framing) => showView(viewer, view, framing),
  sheet: (request) => sheet(viewer, request),
  timing: (animation) => timing(viewer, animation),
  renderer: viewer.renderer,
  viewer,
  project,
  render: () => viewer.render(),
  coverage: () => {
    viewer.render();
    return drawnCoverage(viewer);
  },
  pause,
  params,
  snapshot: (w, h, t) => viewer.snapshot(w, h, t),
  svg: (w, h) => viewer.svg(w, h),
  outlinePixels: () => {
    const pass = renderOutlinePass(viewer.renderer, viewer.scene, viewer.camera, 'lines');
    return { base64: base64(pass.pixels), width: pass.width, height: pass.height };
  },
};
window.addEventListener('resize', () => viewer.render());
// A still picture's page (the CLI's) encodes PNGs: the encoder starts while the content loads.
if (params.render) startEncoder();
/** The page's first load, shown or failed (start never throws). */
const started = start();
