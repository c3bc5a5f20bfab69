// The page around the panels: the buttons that open the hidden file pickers (a button is
// reachable with Tab and announced as a button; a label for a hidden input is neither), the
// skip links, and the larger-text (presenter) mode, remembered in localStorage.

const presenterKey = 'anechoic-lab.presenter';

const focusable = 'button, input, select, textarea, a[href], [tabindex]:not([tabindex="-1"])';

/** The first control inside `root` a person can use now (shown, enabled). */
export function firstControl(root) {
  return [...root.querySelectorAll(focusable)].find((el) => !el.disabled && el.getClientRects().length > 0) ?? null;
}

function readFlag(key) {
  try {
    return localStorage.getItem(key) === '1';
  } catch {
    return false; // storage refused (private mode, sandboxed frame): the default
  }
}

function writeFlag(key, on) {
  try {
    localStorage.setItem(key, on ? '1' : '0');
  } catch {
    // not remembered, still applied
  }
}

export function setPresenterMode(on, button = document.getElementById('presenter-mode')) {
  document.documentElement.classList.toggle('presenter', on);
  button?.setAttribute('aria-pressed', String(on));
  document.body.dataset.presenter = on ? 'on' : 'off';
}

export function wirePageChrome(doc = document) {
  for (const button of doc.querySelectorAll('button[data-opens]')) {
    button.addEventListener('click', () => doc.getElementById(button.dataset.opens).click());
  }
  // A skip link moves focus to the first usable control of its target ("Analyse the walks"
  // before there is a model, the first style slider after), not just to the section.
  for (const link of doc.querySelectorAll('a[data-skip]')) {
    link.addEventListener('click', (event) => {
      const target = doc.getElementById(link.dataset.skip);
      const control = target && firstControl(target);
      if (!control) return;
      event.preventDefault();
      control.focus();
      control.scrollIntoView({ block: 'nearest' });
    });
  }
  const presenter = doc.getElementById('presenter-mode');
  setPresenterMode(readFlag(presenterKey), presenter);
  presenter.addEventListener('click', () => {
    const on = presenter.getAttribute('aria-pressed') !== 'true';
    setPresenterMode(on, presenter);
    writeFlag(presenterKey, on);
  });
}
