// One standalone SVG of a plot as shown: its title, its legends and the plot itself, at the plot's
// own size. Observable Plot returns a bare <svg>, or, with a legend, a <figure> holding the legends
// (a ramp <svg>, or a <div> of swatches: 15 px <svg>s beside text) before the plot's <svg>; the
// export used to pick the first <svg> it met, a 15 x 15 px swatch.
import { fontSize } from './plot-style.js';

const ns = 'http://www.w3.org/2000/svg';
export const exportColors = { text: '#e8e8e8', background: '#1d2026' };
const pad = 8;
const gap = 6;
const legendFont = `${fontSize}px system-ui, sans-serif`; // the plots' legends are set to it (figure.js legendStyle)
const titleFont = `600 ${fontSize}px system-ui, sans-serif`;

let measureContext;
function textWidth(text, font) {
  measureContext ??= document.createElement('canvas').getContext('2d');
  measureContext.font = font;
  return measureContext.measureText(text).width;
}

function svgSize(svg) {
  const width = Number(svg.getAttribute('width'));
  const height = Number(svg.getAttribute('height'));
  if (width > 0 && height > 0) return { width, height };
  const box = svg.getBoundingClientRect();
  return { width: box.width, height: box.height };
}

function element(name, attributes, text) {
  const node = document.createElementNS(ns, name);
  for (const [key, value] of Object.entries(attributes)) node.setAttribute(key, String(value));
  if (text !== undefined) node.textContent = text;
  return node;
}

/** A copy of `svg` placed at (x, y) in the export, at its own size. */
function placed(svg, x, y) {
  const copy = svg.cloneNode(true);
  const { width, height } = svgSize(svg);
  copy.setAttribute('x', String(x));
  copy.setAttribute('y', String(y));
  copy.setAttribute('width', String(width));
  copy.setAttribute('height', String(height));
  return copy;
}

/** Swatches (each a small <svg> and its label) laid out in rows no wider than `maxWidth`. */
function swatchRows(div, top, maxWidth, out) {
  let x = pad;
  let y = top;
  let rowHeight = 0;
  for (const swatch of div.querySelectorAll('[class$="-swatch"]')) {
    const mark = swatch.querySelector('svg');
    if (!mark) continue;
    const label = swatch.textContent.trim();
    const { width, height } = svgSize(mark);
    const itemWidth = width + 5 + textWidth(label, legendFont);
    if (x > pad && x + itemWidth > maxWidth - pad) {
      x = pad;
      y += rowHeight + 4;
      rowHeight = 0;
    }
    out.append(placed(mark, x, y));
    out.append(element('text', { x: x + width + 5, y: y + height / 2, 'dominant-baseline': 'central', fill: 'currentColor', style: `font:${legendFont}` }, label));
    x += itemWidth + 12;
    rowHeight = Math.max(rowHeight, height);
  }
  return y + rowHeight;
}

/**
 * The export of `picture` (Plot's svg or figure) with `title` above it: an <svg> element (not in the
 * document) whose width and height are the figure's full size in CSS pixels.
 */
export function figureSvg(picture, title) {
  const children = picture.tagName.toLowerCase() === 'svg' ? [picture] : [...picture.children];
  const svgs = children.filter((c) => c.tagName.toLowerCase() === 'svg');
  const width = Math.ceil(Math.max(200, title ? textWidth(title, titleFont) : 0, ...svgs.map((s) => svgSize(s).width)) + 2 * pad);
  const out = element('svg', { xmlns: ns, version: '1.1', style: `color:${exportColors.text}` });
  const background = element('rect', { width: '100%', height: '100%', fill: exportColors.background });
  out.append(background);
  let y = pad;
  if (title) {
    out.append(element('text', { x: pad, y: y + fontSize, fill: 'currentColor', style: `font:${titleFont}` }, title));
    y += fontSize + gap + 4;
  }
  for (const child of children) {
    const tag = child.tagName.toLowerCase();
    if (tag === 'style' || tag === 'script') continue;
    if (tag === 'svg') {
      out.append(placed(child, pad, y));
      y += svgSize(child).height + gap;
    } else if (child.querySelector('svg')) {
      y = swatchRows(child, y, width, out) + gap;
    } else if (child.textContent.trim()) {
      out.append(element('text', { x: pad, y: y + fontSize - 2, fill: 'currentColor', style: `font:${legendFont}` }, child.textContent.trim()));
      y += fontSize + 4 + gap;
    }
  }
  const height = Math.ceil(y - gap + pad);
  out.setAttribute('width', String(width));
  out.setAttribute('height', String(height));
  out.setAttribute('viewBox', `0 0 ${width} ${height}`);
  return out;
}

export function serializeSvg(svg) {
  return new XMLSerializer().serializeToString(svg);
}

/** PNG (a Blob) of an export svg, at `scale` device pixels per CSS pixel. */
export async function svgToPng(svg, scale = 2) {
  const width = Number(svg.getAttribute('width'));
  const height = Number(svg.getAttribute('height'));
  const url = URL.createObjectURL(new Blob([serializeSvg(svg)], { type: 'image/svg+xml' }));
  try {
    const image = new Image();
    image.src = url;
    await image.decode();
    const canvas = document.createElement('canvas');
    canvas.width = Math.round(width * scale);
    canvas.height = Math.round(height * scale);
    const context = canvas.getContext('2d');
    context.fillStyle = exportColors.background;
    context.fillRect(0, 0, canvas.width, canvas.height);
    context.drawImage(image, 0, 0, canvas.width, canvas.height);
    return await new Promise((resolve, reject) => canvas.toBlob((blob) => (blob ? resolve(blob) : reject(new Error('the PNG could not be made'))), 'image/png'));
  } finally {
    URL.revokeObjectURL(url);
  }
}
