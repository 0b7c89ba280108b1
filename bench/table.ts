/**
 * The suite's one table: each figure with its baseline from the same run, the ratio and the
 * target, as Markdown; and the checks that every benchmark measured what it says (the same in a
 * smoke run, which asserts no timing). Pure: it reads the suite's JSON document.
 */

/** One row: a figure, what it is held against in the same run, and its target. */
export interface Figure {
  bench: string;
  figure: string;
  value: string;
  /** The same run's baseline: what it is and its value. */
  baseline?: string;
  /** value over baseline, or baseline over value: as the figure's target reads. */
  ratio?: string;
  target?: string;
  /** Whether the target holds; undefined where there is none. */
  met?: boolean;
}

const num = (v: number, digits = 1) =>
  Number.isFinite(v) ? v.toLocaleString('en-US', { maximumFractionDigits: digits }) : String(v);
const ms = (v: number) => `${num(v, v < 10 ? 2 : 1)} ms`;
const times = (v: number) => `${num(v, 2)}x`;

/** The Markdown table of `figures`, one row each. */
export function markdownTable(figures: readonly Figure[]): string {
  const head = '| benchmark | figure | value | same-run baseline | ratio | target | met |';
  const rule = '|---|---|---|---|---|---|---|';
  const cell = (s: string | undefined) => (s ?? '').replaceAll('|', '\\|');
  const rows = figures.map(
    (f) =>
      `| ${cell(f.bench)} | ${cell(f.figure)} | ${cell(f.value)} | ${cell(f.baseline)} | ${cell(f.ratio)} | ${cell(f.target)} | ${f.met === undefined ? '' : f.met ? 'yes' : '**no**'} |`,
  );
  return `${[head, rule, ...rows].join('\n')}\n`;
}

/** The machine and run a table came from, as one Markdown line. */
export function machineLine(doc: {
  date: string;
  node: string;
  machine: { cpus: number; cpuModel: string; loadBefore: number; loadAfter: number };
  browser?: string;
  smoke?: boolean;
}): string {
  const m = doc.machine;
  return `${doc.date.slice(0, 10)}, ${m.cpus} x ${m.cpuModel}, node ${doc.node}${doc.browser ? `, ${doc.browser} (SwiftShader)` : ''}, load ${m.loadBefore} before, ${m.loadAfter} after${doc.smoke ? ' (smoke run: timings mean nothing)' : ''}`;
}

export { ms, num, times };
