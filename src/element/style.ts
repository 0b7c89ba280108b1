/** `<md3-viewer>`'s shadow DOM style, its parts and CSS custom properties. */
import { POSTER_STYLE } from './poster.js';

const STYLE = `${POSTER_STYLE}
:host { display: inline-block; position: relative; width: 300px; height: 150px;
  overflow: hidden; contain: layout paint; vertical-align: middle; outline-offset: 2px; }
:host([hidden]) { display: none; }
canvas { display: block; width: 100%; height: 100%; touch-action: var(--md3-viewer-touch-action, auto); }
canvas.shared { position: absolute; pointer-events: none; }
canvas.veiled + canvas.shared { visibility: hidden; }
:host([camera-controls]) canvas { touch-action: none; cursor: grab; }
[part~="progress"] { position: absolute; left: 0; right: 0; bottom: 0;
  height: var(--md3-viewer-progress-height, 3px);
  background: var(--md3-viewer-progress-track, rgb(0 0 0 / 0.2)); pointer-events: none; }
[part~="progress-bar"] { height: 100%; width: calc(var(--md3-progress, 0) * 100%);
  background: var(--md3-viewer-progress-color, #4c8dff); }
[part~="error"] { position: absolute; left: 0; right: 0; bottom: 0; margin: 0;
  padding: var(--md3-viewer-error-padding, 0.4em 0.6em);
  font: var(--md3-viewer-error-font, 12px/1.3 system-ui, sans-serif);
  color: var(--md3-viewer-error-color, #fff);
  background: var(--md3-viewer-error-background, rgb(150 24 24 / 0.88));
  overflow-wrap: anywhere; max-height: 100%; overflow: auto; }
[hidden] { display: none !important; }
`;

/** One constructed stylesheet for every element's shadow root (made on first use). */
let sheet: CSSStyleSheet | undefined;

/**
 * The element's style in its shadow root as a constructed stylesheet, which a
 * Content-Security-Policy of `style-src 'self'` allows (a `<style>` element it blocks); a
 * `<style>` only where the browser cannot construct stylesheets.
 */
export function adoptStyle(shadow: ShadowRoot): void {
  if (typeof CSSStyleSheet === 'function' && 'adoptedStyleSheets' in shadow) {
    try {
      sheet ??= new CSSStyleSheet();
      if (sheet.cssRules.length === 0) sheet.replaceSync(STYLE);
      shadow.adoptedStyleSheets = [sheet];
      return;
    } catch {
      // No constructable stylesheets: the <style> below.
    }
  }
  const style = document.createElement('style');
  style.textContent = STYLE;
  shadow.append(style);
}
