/**
 * What one content (one VirtualFS and everything read from it) may cost: decoded texture pixels
 * held and shader script text, each a running total against a limit; bytes inflated from
 * archives and bytes an archive read by ranges fetches, totals of each load (one model or player
 * shown: {@link ContentBudget.forLoad}); bytes downloaded whole; and whether MD3 counts past the
 * format's maxima are read. A load over a limit fails with a {@link BudgetError} naming the limit
 * and the file; what was shown before is kept, and the other files of the content still load.
 */
import { MD3ToonError, type MD3ToonErrorCategory, type MD3ToonErrorOptions } from './error.js';

const MiB = 1024 * 1024;

/** The running totals a {@link ContentBudget} keeps. */
export type BudgetName = 'download' | 'inflated' | 'texturePixels' | 'shaderText';

/** The limits of a {@link ContentBudget}. */
export interface BudgetLimits {
  /**
   * Bytes fetched over the network for the content (responses read, whole or in part); what an
   * archive read by ranges fetches for one load counts against that load's total.
   */
  readonly download: number;
  /**
   * Bytes extracted from archives by one load (a model or a player shown, the budget of
   * {@link ContentBudget.forLoad}; reads outside a load count against the content's own total),
   * each read counted at its entry's size, failed ones too.
   */
  readonly inflated: number;
  /**
   * Pixels of the textures decoded and held at once (4 bytes each in memory, again on the GPU):
   * a ContentCache lets go of textures nothing shows before it refuses one.
   */
  readonly texturePixels: number;
  /** Characters of shader script text read, in total. */
  readonly shaderText: number;
  /**
   * Bytes of any one file read from the content (an archive's entry, a loose file, a model
   * fetched alone), checked before it is inflated: what one model can cost once parsed (about
   * three times its size, and as much again on the GPU). Archives themselves count against
   * `download`.
   */
  readonly file: number;
  /**
   * Read MD3 files with more frames, surfaces, vertices or triangles than the format allows
   * (qfiles.h: 1024, 32, 4096 and 8192): false refuses them, as a model made for the game never
   * needs more.
   */
  readonly largeModels: boolean;
}

/**
 * The defaults: sized so that one content stays well within what a phone's browser tab may use
 * (the worst case measured is in the README).
 */
export const BUDGET_DEFAULTS: Readonly<BudgetLimits> = Object.freeze({
  download: 256 * MiB,
  inflated: 256 * MiB,
  texturePixels: 32 * MiB,
  shaderText: 8 * MiB,
  file: 32 * MiB,
  largeModels: false,
});

/** How each total is named to users: the setting that raises it, and its unit. */
export const BUDGET_INFO: Readonly<
  Record<BudgetName, { readonly setting: string; readonly what: string; readonly unit: string }>
> = Object.freeze({
  download: { setting: 'max-download', what: 'download', unit: 'bytes' },
  inflated: { setting: 'max-inflated', what: 'inflated', unit: 'bytes' },
  texturePixels: { setting: 'max-texture-pixels', what: 'texture', unit: 'pixels' },
  shaderText: { setting: 'max-shader-text', what: 'shader text', unit: 'characters' },
});

/** The totals a load's budget keeps of its own ({@link ContentBudget.forLoad}). */
const PER_LOAD: ReadonlySet<BudgetName> = new Set(['inflated', 'download']);

/** What a {@link BudgetError} names: one of the totals, or the size of one file. */
export type BudgetLimit = BudgetName | 'file';

/** Stable codes of {@link BudgetError}. */
export type BudgetErrorCode = 'OVER_BUDGET';

/** What a {@link BudgetError} is made with. */
export interface BudgetErrorOptions extends MD3ToonErrorOptions {
  readonly file: string;
  readonly limit: BudgetLimit;
  readonly max: number;
  readonly used: number;
  readonly requested: number;
}

/** A file that would take one of the content's totals past its limit. */
export class BudgetError extends MD3ToonError<BudgetErrorCode> {
  static readonly categories: Readonly<Record<BudgetErrorCode, MD3ToonErrorCategory>> =
    Object.freeze({ OVER_BUDGET: 'limit' });

  override readonly name = 'BudgetError';
  declare readonly file: string;
  /** Which total, or `file` for one file's size. */
  readonly limit: BudgetLimit;
  /** Its limit. */
  readonly max: number;
  /** What the content had used before this file. */
  readonly used: number;
  /** What this file asked for. */
  readonly requested: number;

  constructor(code: BudgetErrorCode, message: string, options: BudgetErrorOptions) {
    super(code, BudgetError.categories[code], `${options.file}: ${message}`, message, options);
    this.limit = options.limit;
    this.max = options.max;
    this.used = options.used;
    this.requested = options.requested;
  }
}

/** "256 MiB" for a byte count, "32 Mi pixels" for pixels, "8 Mi characters". */
export function formatAmount(amount: number, unit: string): string {
  const [value, prefix] =
    amount >= MiB ? [amount / MiB, 'Mi'] : amount >= 1024 ? [amount / 1024, 'Ki'] : [amount, ''];
  const text = Number.isInteger(value) ? String(value) : value.toFixed(1);
  if (unit === 'bytes') return `${text} ${prefix}B`;
  return prefix === '' ? `${text} ${unit}` : `${text} ${prefix} ${unit}`;
}

/**
 * The running totals of one content against its limits. Share one between everything that
 * reads for that content (the VirtualFS, its ContentCache, the loader that downloads it); each
 * load of a model or player from it reads under its own {@link forLoad}.
 *
 * @example
 * const budget = new ContentBudget({ texturePixels: 64 * 1024 * 1024 });
 * budget.charge('texturePixels', 4096 * 4096, 'models/x/skin.tga'); // throws BudgetError when over
 */
export class ContentBudget {
  readonly limits: Readonly<BudgetLimits>;
  /** The content's budget, for a load's ({@link forLoad}): every total but `inflated` is its. */
  #content: ContentBudget | undefined;
  readonly #used: Record<BudgetName, number> = {
    download: 0,
    inflated: 0,
    texturePixels: 0,
    shaderText: 0,
  };

  /** @throws RangeError for a limit that is not a non-negative number */
  constructor(limits: Partial<BudgetLimits> = {}) {
    const resolved = { ...BUDGET_DEFAULTS };
    for (const key of Object.keys(BUDGET_INFO) as BudgetName[]) {
      const value = limits[key];
      if (value === undefined) continue;
      if (typeof value !== 'number' || Number.isNaN(value) || value < 0) {
        throw new RangeError(`budget: ${key} must be a non-negative number, got ${value}`);
      }
      resolved[key] = value;
    }
    if (limits.file !== undefined) {
      if (typeof limits.file !== 'number' || Number.isNaN(limits.file) || limits.file < 0) {
        throw new RangeError(`budget: file must be a non-negative number, got ${limits.file}`);
      }
      resolved.file = limits.file;
    }
    if (limits.largeModels !== undefined) resolved.largeModels = limits.largeModels === true;
    this.limits = Object.freeze(resolved);
  }

  /**
   * A budget for one load from this content (a model, a player and its images): the same limits,
   * and its own `inflated` and `download` totals, so that what bounds inflating (and fetching the
   * ranges of an archive read by ranges) is what one showing costs, not all a session ever did
   * (a viewer going through 300 players of a game folder, a batch of 300 pictures). Its other
   * totals are this budget's: the content reads its scripts once and holds its textures across
   * loads.
   *
   * @example
   * const load = vfs.budget.forLoad(); // what VirtualFS.forLoad reads under
   */
  forLoad(): ContentBudget {
    const load = new ContentBudget(this.limits);
    load.#content = this.#content ?? this;
    return load;
  }

  /** The budget that keeps the total of `name`: the content's, but a load's own per-load totals. */
  #keeper(name: BudgetName): ContentBudget {
    return PER_LOAD.has(name) || this.#content === undefined ? this : this.#content;
  }

  /**
   * What the content has used of each total (`inflated` and `download`: this load's, for a
   * load's budget).
   */
  get used(): Readonly<Record<BudgetName, number>> {
    const content = this.#content;
    return content === undefined
      ? { ...this.#used }
      : { ...content.#used, inflated: this.#used.inflated, download: this.#used.download };
  }

  /** What is left of `name`. */
  left(name: BudgetName): number {
    return Math.max(0, this.limits[name] - this.#keeper(name).#used[name]);
  }

  /**
   * Counts `amount` against `name`, or throws and counts nothing when it would go over.
   * @throws {@link BudgetError} `OVER_BUDGET` naming the limit and `file`
   */
  charge(name: BudgetName, amount: number, file: string): void {
    const keeper = this.#keeper(name);
    if (keeper !== this) {
      keeper.charge(name, amount, file);
      return;
    }
    const used = this.#used[name];
    const max = this.limits[name];
    if (used + amount > max) {
      const { setting, what, unit } = BUDGET_INFO[name];
      const before = used > 0 ? ` (${formatAmount(used, unit)} used before it)` : '';
      throw new BudgetError(
        'OVER_BUDGET',
        `over the ${what} budget: ${formatAmount(amount, unit)} more would pass the limit of ${formatAmount(max, unit)}${before}; the ${setting} setting raises it`,
        { file, limit: name, max, used, requested: amount },
      );
    }
    this.#used[name] = used + amount;
  }

  /**
   * Checks one file's size against the `file` limit (nothing is counted).
   * @throws {@link BudgetError} `OVER_BUDGET` with limit `file`
   */
  checkFile(size: number, file: string): void {
    const max = this.limits.file;
    if (size > max) {
      throw new BudgetError(
        'OVER_BUDGET',
        `${formatAmount(size, 'bytes')}, over the limit of ${formatAmount(max, 'bytes')} for one file; the max-file setting raises it`,
        { file, limit: 'file', max, used: 0, requested: size },
      );
    }
  }

  /**
   * Gives back `amount` of `name` charged for something that was not kept (a decode that failed)
   * or is let go of (a texture freed).
   */
  release(name: BudgetName, amount: number): void {
    const keeper = this.#keeper(name);
    keeper.#used[name] = Math.max(0, keeper.#used[name] - amount);
  }
}
