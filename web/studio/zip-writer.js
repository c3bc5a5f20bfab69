// One zip built entry by entry (fflate's streaming Zip): text is deflated, media that is compressed
// already (video, PNG) is stored as it is. finish() -> Blob.
import { Zip, ZipDeflate, ZipPassThrough, strToU8 } from 'fflate';

export class ZipWriter {
  #chunks = [];
  #zip;
  #done;
  #bytes = 0;

  constructor() {
    this.#done = new Promise((resolve, reject) => {
      this.#zip = new Zip((error, chunk, final) => {
        if (error) reject(error);
        else {
          this.#chunks.push(chunk);
          this.#bytes += chunk.length;
          if (final) resolve();
        }
      });
    });
  }

  /** Adds `name` with `content` (a string or bytes); compressed text, stored media. */
  add(name, content) {
    const text = typeof content === 'string';
    const entry = text ? new ZipDeflate(name, { level: 6 }) : new ZipPassThrough(name);
    this.#zip.add(entry);
    entry.push(text ? strToU8(content) : content, true);
  }

  get bytes() {
    return this.#bytes;
  }

  async finish() {
    this.#zip.end();
    await this.#done;
    return new Blob(this.#chunks, { type: 'application/zip' });
  }
}
