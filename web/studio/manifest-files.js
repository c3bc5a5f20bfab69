// The files a person opens to regenerate a set: manifest.json and its model file, or the set's zip
// (which holds both). Untrusted: sizes are checked before anything is read, the manifest is told
// from the model by its format, and the model is the file the manifest names when there is a choice.
import { unzipSync, strFromU8 } from 'fflate';

const maxFileBytes = 64 * 1024 * 1024;   // a model is a few MB; the core refuses manifests over 8 MiB
const maxZipBytes = 1024 * 1024 * 1024;  // a set zip with videos

function isManifest(text) {
  return /"format"\s*:\s*"anechoic-lab-stimuli"/.test(text.slice(0, 4096));
}

// Only the JSON entries of a zip are inflated, each checked against the limit first.
function jsonEntries(bytes) {
  let entries;
  try {
    entries = unzipSync(bytes, { filter: (f) => f.name.endsWith('.json') && f.originalSize <= maxFileBytes });
  } catch (error) {
    throw new Error(`the zip cannot be read (${error.message})`);
  }
  return Object.entries(entries).map(([name, data]) => ({ name: name.split('/').pop(), text: strFromU8(data) }));
}

/** [File] -> {manifestText, modelText, modelFile}; throws with the reason. */
export async function readManifestFiles(files) {
  const texts = [];
  for (const file of files) {
    const zip = file.name.toLowerCase().endsWith('.zip');
    if (file.size > (zip ? maxZipBytes : maxFileBytes)) throw new Error(`${file.name} is too large (${(file.size / 1e6).toFixed(0)} MB)`);
    if (zip) texts.push(...jsonEntries(new Uint8Array(await file.arrayBuffer())));
    else texts.push({ name: file.name, text: await file.text() });
  }
  const manifests = texts.filter((t) => isManifest(t.text));
  if (manifests.length !== 1) {
    throw new Error(manifests.length ? 'more than one stimulus manifest among the files: open one set at a time'
      : 'no stimulus manifest (a manifest.json of format anechoic-lab-stimuli) among the files');
  }
  const [manifest] = manifests;
  let named = null;
  try {
    named = JSON.parse(manifest.text).model?.file ?? null;
  } catch {
    // not JSON: the core's reader says where
  }
  const others = texts.filter((t) => t !== manifest && t.name !== 'design.json');
  const model = others.find((t) => t.name === named) ?? (others.length === 1 ? others[0] : null);
  if (!model) throw new Error(`the model file is missing: open ${named ?? 'the model file'} together with ${manifest.name}`);
  return { manifestText: manifest.text, modelText: model.text, modelFile: model.name };
}
