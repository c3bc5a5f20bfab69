// A plot in a panel, with its exports: PNG and SVG of the picture, CSV of the data behind it.
import { download } from '../exports/download.js';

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
  figure.append(picture);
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
  const svg = () => (picture.tagName.toLowerCase() === 'svg' ? picture : picture.querySelector('svg:last-of-type'));
  button('PNG', async () => download(await svgToPng(svg()), `${fileStem}.png`));
  button('SVG', () => download(serialize(svg()), `${fileStem}.svg`, 'image/svg+xml'));
  button('CSV', () => download(csv(), `${fileStem}.csv`, 'text/csv'));
  figure.append(actions);
  container.replaceChildren(figure);
  return figure;
}

function serialize(svg) {
  const copy = svg.cloneNode(true);
  copy.setAttribute('xmlns', 'http://www.w3.org/2000/svg');
  // Plot styles text with currentColor; pin it so the file reads the same anywhere.
  copy.setAttribute('style', `${copy.getAttribute('style') ?? ''};color:#e8e8e8;background:#1d2026`);
  return new XMLSerializer().serializeToString(copy);
}

async function svgToPng(svg, scale = 2) {
  const { width, height } = svg.getBoundingClientRect();
  const url = URL.createObjectURL(new Blob([serialize(svg)], { type: 'image/svg+xml' }));
  try {
    const image = new Image();
    image.src = url;
    await image.decode();
    const canvas = document.createElement('canvas');
    canvas.width = Math.ceil(width * scale);
    canvas.height = Math.ceil(height * scale);
    const context = canvas.getContext('2d');
    context.fillStyle = '#1d2026';
    context.fillRect(0, 0, canvas.width, canvas.height);
    context.drawImage(image, 0, 0, canvas.width, canvas.height);
    return await new Promise((resolve) => canvas.toBlob(resolve, 'image/png'));
  } finally {
    URL.revokeObjectURL(url);
  }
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

/** Okabe–Ito colours, safe for colour-blind viewers. */
export const palette = ['#56b4e9', '#e69f00', '#009e73', '#f0e442', '#0072b2', '#d55e00', '#cc79a7', '#999999'];
