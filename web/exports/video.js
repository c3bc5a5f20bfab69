// A WebM video of the view: MediaRecorder on the canvas stream, at a chosen resolution.
export async function recordCanvas(viewer, { seconds, width, height, fps = 60 }) {
  if (typeof MediaRecorder === 'undefined') throw new Error('this browser cannot record video (no MediaRecorder)');
  // VP8 first: it encodes several times faster than VP9 in software, so no frames are dropped.
  const type = ['video/webm;codecs=vp8', 'video/webm;codecs=vp9', 'video/webm'].find((t) => MediaRecorder.isTypeSupported(t));
  if (!type) throw new Error('this browser cannot record WebM video');
  const restore = viewer.fixSize(width, height);
  try {
    const stream = viewer.renderer.domElement.captureStream(fps);
    const recorder = new MediaRecorder(stream, { mimeType: type, videoBitsPerSecond: 8_000_000 });
    const chunks = [];
    recorder.ondataavailable = (event) => event.data.size && chunks.push(event.data);
    const stopped = new Promise((resolve, reject) => {
      recorder.onstop = resolve;
      recorder.onerror = (event) => reject(event.error ?? new Error('recording failed'));
    });
    recorder.start(1000);
    await new Promise((resolve) => setTimeout(resolve, seconds * 1000));
    recorder.stop();
    await stopped;
    for (const track of stream.getTracks()) track.stop();
    return new Blob(chunks, { type: 'video/webm' });
  } finally {
    restore();
  }
}
