// A plot in a panel, with its exports: PNG and SVG of the picture, CSV of the data behind it.
import { download } from '../exports/download.js';
import { figureSvg, serializeSvg, svgToPng } from './figure-export.js';

/**
 * Renders `render()` (an Observable Plot SVG or figure) into `container` with a caption and
 * export buttons. csv() returns the plot's data as CSV text; fileStem names the files.
 */
export function showFigure(container, { title, help, render, csv, fileStem }) {
  const figure = document.createElement('figure');
  figure.className = 'plot';
  const caption = document.createElement('figcaption');
  caption.textContent = title;
  figure.append(caption);
  if (help) {
    const p = document.createElement('p');
    p.className = 'help';
    p.textContent = help;
    figure.append(p);
  }
  const picture = render();
  // Drawn at one SVG unit per CSS pixel (never scaled down to fit, which shrank the text under
  // 14 px): a plot wider than its column scrolls sideways in its own box, a Tab stop while it does.
  const scroller = document.createElement('div');
  scroller.className = 'plot-picture';
  scroller.append(picture);
  new ResizeObserver(() => {
    const wide = scroller.scrollWidth > scroller.clientWidth + 1;
    if (wide === (scroller.tabIndex === 0)) return;
    if (wide) {
      scroller.tabIndex = 0;
      scroller.setAttribute('role', 'region');
      scroller.setAttribute('aria-label', `${title} (scrolls sideways)`);
    } else {
      scroller.removeAttribute('tabindex');
      scroller.removeAttribute('role');
      scroller.removeAttribute('aria-label');
    }
  }).observe(scroller);
  figure.append(scroller);
  const actions = document.createElement('div');
  actions.className = 'button-row plot-actions';
  const button = (label, action) => {
    const b = document.createElement('button');
    b.type = 'button';
    b.textContent = label;
    b.setAttribute('aria-label', `${label} of ${title}`);
    b.addEventListener('click', action);
    actions.append(b);
  };
  // The whole figure as shown (title, legends, plot), not the first <svg> inside it (a legend swatch).
  const exported = () => figureSvg(picture, title);
  button('PNG', async () => download(await svgToPng(exported()), `${fileStem}.png`));
  button('SVG', () => download(serializeSvg(exported()), `${fileStem}.svg`, 'image/svg+xml'));
  button('CSV', () => download(csv(), `${fileStem}.csv`, 'text/csv'));
  figure.append(actions);
  container.replaceChildren(figure);
  return figure;
}

/** CSV text from rows of plain objects (header from the first row's keys). */
export function toCsv(rows) {
  if (!rows.length) return '';
  const keys = Object.keys(rows[0]);
  const cell = (v) => {
    const text = typeof v === 'number' ? String(v) : String(v ?? '');
    return /[",\n]/.test(text) ? `"${text.replace(/"/g, '""')}"` : text;
  };
  return `${[keys.join(','), ...rows.map((r) => keys.map((k) => cell(r[k])).join(','))].join('\n')}\n`;
}
