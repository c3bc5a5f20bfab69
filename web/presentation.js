// The one owner of what the stage shows: a loaded file, the synthesised walk or the compare view.
// show() puts the walkers on the stage and says, in one place, what they are (the transport's
// line, body[data-loaded], the name exports take); 'shown' events tell the panels.
export class Presentation extends EventTarget {
  /** stage, avatar (avatar-controls.js), exportPanel; info: the transport's text line; dropHint: the empty stage's hint. */
  constructor({ stage, avatar, exportPanel, info, dropHint }) {
    super();
    Object.assign(this, { stage, avatar, exportPanel, info, dropHint });
    this.kind = null; // 'file' | 'synthesis' | 'compare' | null
    this.name = 'walk'; // the stem of export file names
    this.fileId = null;
  }

  /**
   * kind, name (export stem), info (one line for people), loaded (body[data-loaded]; the name by default),
   * actors ([{skeleton, motion, color?, label?}]: new walkers; omitted when only the motion changed), fileId.
   */
  show({ kind, name, info, loaded = name, actors = null, fileId = null }) {
    if (actors) {
      this.stage.setActors(actors);
      this.avatar.motionChanged();
    }
    this.kind = kind;
    this.name = name;
    this.fileId = fileId;
    this.dropHint.hidden = true;
    this.info.textContent = info;
    document.body.dataset.loaded = loaded;
    this.exportPanel.enable(true);
    this.dispatchEvent(new CustomEvent('shown', { detail: { kind, name, fileId } }));
  }

  /** How the walk is shown (display, dots, camera, travel, speed), for sessions and share links. */
  viewState() {
    return this.stage.viewState();
  }

  /** Applies a saved viewState() to the stage and shows it in the controls. */
  applyViewState(state) {
    this.stage.applyViewState(state);
    this.avatar.showViewState();
  }

  /** Nothing on the stage: the drop hint again. */
  clear() {
    this.stage.setActors([]);
    this.avatar.motionCleared();
    this.kind = null;
    this.name = 'walk';
    this.fileId = null;
    this.dropHint.hidden = false;
    this.info.textContent = '';
    delete document.body.dataset.loaded;
    this.exportPanel.enable(false);
    this.dispatchEvent(new CustomEvent('shown', { detail: { kind: null, name: null, fileId: null } }));
  }
}
