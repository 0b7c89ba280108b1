/**
 * `md3-toon render --report out.json`: what a modder can act on, per picture: the files it came
 * from, its render time, the page's diagnostics, and the textures and skins that were missing;
 * and the same in a few readable lines for stderr.
 */
import type { ItemResult } from './batch.js';
import type { SessionTimings } from './render-page.js';

/** Diagnostic codes that mean something the content names is not there (or not readable). */
const MISSING_CODES: ReadonlySet<string> = new Set([
  'MISSING_IMAGE',
  'BAD_IMAGE',
  'MISSING_SKIN',
  'NO_SKIN_FILES',
]);

/** One picture of the report. */
export interface ReportItem {
  label: string;
  out: string;
  ok: boolean;
  /** Why it failed (one line), for one that did. */
  error?: string;
  /** Milliseconds to show, take and write it (0 for one refused before the browser). */
  renderMs: number;
  /** The packs and folders the content was mounted from. */
  sources: readonly string[];
  /** The content's files it is drawn from (models, skins, shader scripts, images). */
  files: readonly string[];
  diagnostics: readonly { code: string; message: string }[];
  /** The diagnostics that name a texture or skin that is missing or unreadable. */
  missing: readonly { code: string; message: string }[];
}

/** The whole report: the split of the time, and every picture. */
export interface RenderReport {
  /** Milliseconds: the browser's start and its page (undefined when none started), and all. */
  timings: { browserMs?: number; pageMs?: number; totalMs: number };
  written: number;
  failed: number;
  items: ReportItem[];
}

/** The report of a `render` call's results. */
export function buildReport(
  results: readonly ItemResult[],
  session: SessionTimings | undefined,
  totalMs: number,
): RenderReport {
  const round = (ms: number) => Math.round(ms);
  const items = results.map(
    (r): ReportItem => ({
      label: r.label,
      out: r.out,
      ok: r.ok,
      ...(r.error !== undefined ? { error: r.error } : {}),
      renderMs: round(r.ms),
      sources: r.sources,
      files: r.files,
      diagnostics: r.diagnostics,
      missing: r.diagnostics.filter((d) => MISSING_CODES.has(d.code)),
    }),
  );
  return {
    timings: {
      ...(session ? { browserMs: round(session.browser), pageMs: round(session.page) } : {}),
      totalMs: round(totalMs),
    },
    written: items.filter((i) => i.ok).length,
    failed: items.filter((i) => !i.ok).length,
    items,
  };
}

/** A few lines for stderr: the counts and times, then each picture with something to fix. */
export function formatReportSummary(report: RenderReport): string {
  const s = (ms: number | undefined) => `${((ms ?? 0) / 1000).toFixed(1)} s`;
  const rendered = report.items.filter((i) => i.renderMs > 0).map((i) => i.renderMs);
  const lines = [
    `${report.items.length} pictures: ${report.written} written, ${report.failed} failed, in ${s(report.timings.totalMs)}` +
      (report.timings.browserMs !== undefined
        ? ` (browser start ${s(report.timings.browserMs)}, page ${s(report.timings.pageMs)}, pictures ${s(rendered.reduce((a, b) => a + b, 0))})`
        : ''),
  ];
  for (const item of report.items) {
    if (!item.ok) lines.push(`  ${item.label}: failed: ${item.error ?? ''}`);
    else if (item.missing.length > 0) {
      lines.push(
        `  ${item.label}: ${item.missing.length} missing: ${item.missing.map((d) => d.message).join('; ')}`,
      );
    } else if (item.diagnostics.length > 0) {
      lines.push(`  ${item.label}: ${item.diagnostics.length} diagnostics (see the report)`);
    }
  }
  return `${lines.join('\n')}\n`;
}
