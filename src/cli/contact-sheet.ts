/**
 * A contact sheet of a batch's pictures (`md3-toon render --all --out-dir DIR --sheet FILE.png`):
 * every picture in a near-square grid, each with its name under it. Composed by the browser the
 * batch already has open (its 2D canvas decodes the PNGs and draws the labels), so the command
 * needs no PNG or font library.
 */
import type { PageSession } from './render-page.js';

/** One picture of the sheet. */
export interface ContactPicture {
  png: Uint8Array;
  label: string;
}

/** How the sheet is laid out. */
export interface ContactSheetOptions {
  /** Cells to a row (default: a near-square grid). */
  columns?: number;
  /** The label strip's height under each picture in pixels; 0: no labels (default 16). */
  labelHeight?: number;
  /**
   * The sheet's background, 0xrrggbb (the labels' colour contrasts with it), or `transparent`
   * (alpha 0 between the pictures; grey labels, readable on light and dark pages).
   */
  background?: number | 'transparent';
}

export const CONTACT_SHEET_DEFAULTS: Required<Omit<ContactSheetOptions, 'columns'>> = {
  labelHeight: 16,
  background: 0x20242c,
};

/** The cells' size (the largest picture's) and the sheet's grid, for `count` pictures. */
export interface ContactLayout {
  columns: number;
  rows: number;
  cellWidth: number;
  cellHeight: number;
  width: number;
  height: number;
}

/**
 * The sheet of `pictures` as a PNG, drawn on `session`'s page, and its layout; or one line
 * saying why not.
 */
export async function contactSheet(
  session: PageSession,
  pictures: readonly ContactPicture[],
  options: ContactSheetOptions = {},
): Promise<{ png: Buffer; layout: ContactLayout } | string> {
  if (pictures.length === 0) return 'no pictures for the sheet';
  const { labelHeight, background } = { ...CONTACT_SHEET_DEFAULTS, ...options };
  const columns = options.columns ?? Math.max(1, Math.ceil(Math.sqrt(pictures.length)));
  try {
    const drawn = await session.page.evaluate(
      async ({ items, columns, labelHeight, background }) => {
        const bitmaps = await Promise.all(
          items.map((item) => {
            const bytes = Uint8Array.from(atob(item.png), (c) => c.charCodeAt(0));
            return createImageBitmap(new Blob([bytes], { type: 'image/png' }));
          }),
        );
        const cellWidth = Math.max(...bitmaps.map((b) => b.width));
        const pictureHeight = Math.max(...bitmaps.map((b) => b.height));
        const cellHeight = pictureHeight + labelHeight;
        const rows = Math.ceil(items.length / columns);
        const canvas = new OffscreenCanvas(cellWidth * columns, cellHeight * rows);
        const context = canvas.getContext('2d');
        if (!context) throw new Error('no 2D canvas for the sheet');
        let labelColor = '#808080';
        if (background !== 'transparent') {
          context.fillStyle = `#${background.toString(16).padStart(6, '0')}`;
          context.fillRect(0, 0, canvas.width, canvas.height);
          const r = (background >> 16) & 255;
          const g = (background >> 8) & 255;
          const b = background & 255;
          labelColor = 0.2126 * r + 0.7152 * g + 0.0722 * b > 128 ? '#202020' : '#e8e8e8';
        }
        context.font = `${Math.max(8, labelHeight - 5)}px sans-serif`;
        context.textAlign = 'center';
        context.textBaseline = 'middle';
        for (const [i, bitmap] of bitmaps.entries()) {
          const x = (i % columns) * cellWidth;
          const y = Math.floor(i / columns) * cellHeight;
          context.drawImage(bitmap, x + (cellWidth - bitmap.width) / 2, y);
          if (labelHeight > 0) {
            context.fillStyle = labelColor;
            context.fillText(
              items[i].label,
              x + cellWidth / 2,
              y + pictureHeight + labelHeight / 2,
              cellWidth - 4,
            );
          }
        }
        const blob = await canvas.convertToBlob({ type: 'image/png' });
        const out = new Uint8Array(await blob.arrayBuffer());
        let text = '';
        for (let i = 0; i < out.length; i += 0x8000) {
          text += String.fromCharCode(...out.subarray(i, i + 0x8000));
        }
        return {
          png: btoa(text),
          layout: {
            columns,
            rows,
            cellWidth,
            cellHeight,
            width: canvas.width,
            height: canvas.height,
          },
        };
      },
      {
        items: pictures.map((p) => ({
          png: Buffer.from(p.png).toString('base64'),
          label: p.label,
        })),
        columns,
        labelHeight,
        background,
      },
    );
    return { png: Buffer.from(drawn.png, 'base64'), layout: drawn.layout };
  } catch (error) {
    const message = error instanceof Error ? error.message : String(error);
    return `the sheet could not be drawn (${message.split('\n')[0]})`;
  }
}
