// Draws frame k of a stimulus made by the core: a disc of the stimulus's dot diameter at each screen
// position the core computed (px from the image's top-left, y down) on its background colour. No
// geometry here: the camera, projection, timing and manipulations are all the core's.

/**
 * stimulus: {screen: Float64Array frames x dots x 2, dots, dotSizePx, parameters: {width, height, dotColour, backgroundColour}}.
 * scale: canvas pixels per stimulus pixel (the preview draws the same image smaller).
 */
export function paintFrame(ctx, stimulus, k, scale = 1) {
  const { screen, dots, dotSizePx, parameters: p } = stimulus;
  ctx.setTransform(scale, 0, 0, scale, 0, 0);
  ctx.fillStyle = p.backgroundColour;
  ctx.fillRect(0, 0, p.width, p.height);
  ctx.fillStyle = p.dotColour;
  const r = dotSizePx / 2;
  const base = k * dots * 2;
  ctx.beginPath();
  for (let d = 0; d < dots; d++) {
    const x = screen[base + 2 * d];
    const y = screen[base + 2 * d + 1];
    if (!Number.isFinite(x) || !Number.isFinite(y)) continue;
    ctx.moveTo(x + r, y);
    ctx.arc(x, y, r, 0, 2 * Math.PI);
  }
  ctx.fill();
}
