/**
 * `<md3-viewer>`'s poster and progress bar, with model-viewer's slot names: `poster` (what
 * shows until the model is revealed; by default the `poster` image on `--poster-color`) and
 * `progress-bar` (by default a bar along the bottom while loading, gone when done).
 */

/** The poster's and progress bar's part of the element's shadow DOM. */
export const POSTER_STYLE = `
[part~="poster-container"] { position: absolute; inset: 0; background-color: var(--poster-color, transparent); }
[part~="default-poster"] { display: block; width: 100%; height: 100%; object-fit: contain; }
[part~="default-poster"]:not([src]) { display: none; }
canvas.veiled { visibility: hidden; }
`;

export class Poster {
  /** Holds the `poster` slot and, as its default content, the poster image. */
  readonly container: HTMLElement;
  readonly image: HTMLImageElement;
  /** Holds the `progress-bar` slot and, as its default content, the default bar. */
  readonly progressSlot: HTMLSlotElement;
  /** The model's canvas: hidden while the poster is up. */
  readonly #canvas: HTMLElement;

  constructor(canvas: HTMLElement, defaultProgress: HTMLElement) {
    this.#canvas = canvas;
    this.container = document.createElement('div');
    this.container.setAttribute('part', 'poster-container');
    const slot = document.createElement('slot');
    slot.name = 'poster';
    this.image = document.createElement('img');
    this.image.setAttribute('part', 'default-poster');
    this.image.alt = '';
    this.image.decoding = 'async';
    slot.append(this.image);
    this.container.append(slot);
    this.progressSlot = document.createElement('slot');
    this.progressSlot.name = 'progress-bar';
    this.progressSlot.append(defaultProgress);
    this.show();
  }

  /** The `poster` attribute: the default poster's image (none when null). */
  setImage(url: string | null): void {
    if (url === null || url.trim() === '') this.image.removeAttribute('src');
    else this.image.src = url;
  }

  /** Whether the poster is up (the model hidden behind it). */
  get shown(): boolean {
    return !this.container.hidden;
  }

  /** Puts the poster up and hides the model. */
  show(): void {
    this.container.hidden = false;
    this.#canvas.classList.add('veiled');
  }

  /** Takes the poster down; whether it was up. */
  hide(): boolean {
    if (this.container.hidden) return false;
    this.container.hidden = true;
    this.#canvas.classList.remove('veiled');
    return true;
  }
}
