// The video files the studio can write: codec (mediabunny's name), label, extension and MIME type.
export const videoFormats = {
  webm: { codec: 'vp9', label: 'WebM (VP9)', extension: 'webm', mime: 'video/webm' },
  mp4: { codec: 'avc', label: 'MP4 (H.264)', extension: 'mp4', mime: 'video/mp4' },
};
