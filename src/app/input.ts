/**
 * The page's own input, besides the panel: files dropped anywhere or picked with *Open files…*,
 * shift-drag in the view to move the light, and the keys.
 */
import type { VFSFile } from '../formats/vfs.js';
import type { Settings } from '../view/settings.js';
import { filesFromDrop, filesFromList } from './drop.js';
import { fromAngles, toAngles } from './panel.js';
import type { Viewer } from './viewer.js';

/** Dropped or picked files, with a label for them (the file's name, or how many). */
export type OpenFiles = (files: VFSFile[], label: string) => void;

const labelOf = (files: VFSFile[]) =>
  files.length === 1 ? files[0].path : `${files.length} files`;

/** Drag and drop anywhere on the page (the overlay shows while dragging), and the file picker. */
export function listenForFiles(overlay: HTMLElement, picker: HTMLInputElement, open: OpenFiles) {
  let depth = 0;
  window.addEventListener('dragenter', (e) => {
    e.preventDefault();
    depth++;
    overlay.hidden = false;
  });
  window.addEventListener('dragover', (e) => e.preventDefault());
  window.addEventListener('dragleave', () => {
    depth = Math.max(0, depth - 1);
    if (depth === 0) overlay.hidden = true;
  });
  window.addEventListener('drop', (e) => {
    e.preventDefault();
    depth = 0;
    overlay.hidden = true;
    if (!e.dataTransfer) return;
    void filesFromDrop(e.dataTransfer).then((files) => open(files, labelOf(files)));
  });
  picker.addEventListener('change', () => {
    const files = filesFromList(picker.files);
    open(files, labelOf(files));
    picker.value = '';
  });
}

/**
 * Shift-drag in the view moves the light (azimuth, elevation); plain drags orbit as usual.
 * `moved` hears each step, `done` the end of the drag.
 */
export function listenForLightDrag(viewer: Viewer, on: { moved(): void; done(): void }): void {
  const canvas = viewer.renderer.domElement;
  let drag: { x: number; y: number } | undefined;
  canvas.addEventListener('pointerdown', (e) => {
    if (!e.shiftKey) return;
    drag = { x: e.clientX, y: e.clientY };
    viewer.controls.enabled = false;
    canvas.setPointerCapture(e.pointerId);
  });
  canvas.addEventListener('pointermove', (e) => {
    if (!drag) return;
    const { azimuth, elevation } = toAngles(viewer.params.light);
    const az = azimuth + (e.clientX - drag.x) * 0.5;
    const el = Math.max(-89, Math.min(89, elevation - (e.clientY - drag.y) * 0.5));
    drag = { x: e.clientX, y: e.clientY };
    viewer.setLight(fromAngles(((az + 540) % 360) - 180, el));
    on.moved();
  });
  canvas.addEventListener('pointerup', () => {
    if (!drag) return;
    drag = undefined;
    viewer.controls.enabled = true;
    on.done();
  });
}

const MODE_KEYS: Record<string, Settings['mode']> = {
  '1': 'cel',
  '2': 'sketch',
  '3': 'plain',
  '4': 'normals',
};

/** Keys: space play/pause, arrows step, 1-4 modes (`mode` hears the change), R reset the camera. */
export function listenForKeys(viewer: Viewer, mode: (mode: Settings['mode']) => void): void {
  window.addEventListener('keydown', (e) => {
    if (e.target instanceof HTMLInputElement || e.target instanceof HTMLSelectElement) return;
    if (e.key === ' ') {
      viewer.playing = !viewer.playing;
      e.preventDefault();
    } else if (e.key === 'ArrowRight' || e.key === 'ArrowLeft') {
      viewer.playing = false;
      viewer.time = Math.max(0, viewer.time + (e.key === 'ArrowRight' ? 50 : -50));
    } else if (e.key in MODE_KEYS) {
      mode(MODE_KEYS[e.key]);
    } else if (e.key === 'r' || e.key === 'R') {
      viewer.frame();
    }
  });
}
