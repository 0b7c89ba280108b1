/**
 * What the page writes over the view: the status line, the information line with the loader's
 * diagnostics, and the catalogue of the content's players and models to pick from.
 */
import type { PlayerModel } from '../formats/catalogue.js';
import type { ContentCache } from '../three/content.js';
import { flippedRows } from '../three/textures.js';
import type { Viewer } from './viewer.js';

export type Status = 'loading' | 'ready' | 'error';

export interface OverlayElements {
  status: HTMLElement;
  info: HTMLElement;
  catalogue: HTMLElement;
}

/** What a click in the catalogue asks for. */
export type Choice = { player: PlayerModel } | { model: string };

export class Overlay {
  readonly #el: OverlayElements;

  constructor(elements: OverlayElements) {
    this.#el = elements;
  }

  /** The picture alone (md3-toon render): no status or information line. */
  hide(): void {
    this.#el.status.hidden = true;
    this.#el.info.hidden = true;
  }

  /** The status line, and the body's `data-status` (tests and md3-toon render wait on it). */
  status(text: string, state: Status): void {
    this.#el.status.textContent = text;
    this.#el.status.dataset.state = state;
    document.body.dataset.status = state;
  }

  /** The counts, the diagnostics and the missing textures of what is shown. */
  info(viewer: Viewer): void {
    const shown = viewer.shown;
    if (!shown) return;
    const n = viewer.info();
    const diagnostics = shown.diagnostics;
    const info = this.#el.info;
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
      const missing = diagnostics.filter(
        (d) => d.code === 'MISSING_IMAGE' || d.code === 'NO_SHADER',
      );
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

  /**
   * The content's players (with their icons) and models as buttons, when it holds more than one
   * thing; `pick` is told of a click. Hidden otherwise.
   */
  catalogue(
    viewer: Viewer,
    content: ContentCache,
    label: string,
    pick: (choice: Choice) => void,
  ): void {
    const box = this.#el.catalogue;
    const cat = viewer.catalogue();
    box.replaceChildren();
    box.hidden = true;
    if (!cat || cat.players.length + cat.models.length < 2) return;
    const heading = document.createElement('h2');
    heading.textContent = label;
    const list = document.createElement('ul');
    const add = (text: string, data: Record<string, string>, choice: Choice): HTMLElement => {
      const item = document.createElement('li');
      const button = document.createElement('button');
      button.type = 'button';
      button.textContent = text;
      Object.assign(button.dataset, data);
      button.addEventListener('click', () => pick(choice));
      item.append(button);
      list.append(item);
      return button;
    };
    // What the catalogue found wrong with a folder, to mark its entry with.
    const notes = (folder: string) =>
      cat.diagnostics.filter((d) => d.path.startsWith(folder)).map((d) => d.message);
    for (const player of cat.players) {
      const skins = player.skins.map((s) => s.name).join(', ') || 'no skins';
      const button = add(`${player.name} (${skins})`, { player: player.name }, { player });
      const why = notes(player.folder);
      if (player.skins.length === 0) {
        why.push(`${player.folder}: no .skin files: drawn with the models' own shaders`);
      }
      if (why.length > 0) markIncomplete(button, why);
      const icon = player.skins[0]?.icon;
      if (icon) void addIcon(content, icon, button);
    }
    // A player folder missing a part is no player: listed with the reason, its models below.
    for (const d of cat.diagnostics.filter((x) => x.code === 'MISSING_PART')) {
      const item = document.createElement('li');
      item.className = 'incomplete';
      item.dataset.missing = d.path;
      item.textContent = d.message;
      list.append(item);
    }
    for (const model of cat.models) add(model.path, { model: model.path }, { model: model.path });
    box.append(heading, list);
    box.hidden = false;
  }
}

/** Marks a catalogue entry as incomplete: a sign after its name, the reasons as its title. */
function markIncomplete(button: HTMLElement, reasons: string[]): void {
  button.dataset.incomplete = '';
  button.title = reasons.join('\n');
  const sign = document.createElement('span');
  sign.className = 'warning';
  sign.textContent = ' ⚠';
  sign.setAttribute('aria-label', `incomplete: ${reasons.join('; ')}`);
  button.append(sign);
}

/** The player's icon (icon_default.tga) before its name, 24 px. */
async function addIcon(content: ContentCache, path: string, button: HTMLElement): Promise<void> {
  try {
    const { texture } = await content.image(path);
    const { data: stored, width, height } = texture.image as ImageData;
    // The texture keeps its rows bottom first, as WebGL reads them.
    const data = flippedRows(stored, width, height);
    // A canvas, not an <img> of a data: URL, which a policy of img-src 'self' blocks.
    const icon = document.createElement('canvas');
    icon.width = width;
    icon.height = height;
    icon
      .getContext('2d')
      ?.putImageData(new ImageData(new Uint8ClampedArray(data), width, height), 0, 0);
    icon.className = 'icon';
    icon.setAttribute('aria-hidden', 'true');
    button.prepend(icon);
  } catch {
    // No icon: the name alone.
  }
}
