// Records every Content-Security-Policy violation of the page (an external script, as the
// policy under test allows no inline one).
declare global {
  interface Window {
    cspViolations: string[];
  }
}
window.cspViolations = [];
document.addEventListener('securitypolicyviolation', (e) => {
  window.cspViolations.push(`${e.violatedDirective}: ${e.blockedURI || 'inline'}`);
});

export {};
