// The Avatar panel and the transport bar: display mode, dots, camera, travel, speed, play/scrub.
// The stage holds the state (stage.viewState()); these controls set it and show it.
import { parts } from './dom.js';
import { prefersReducedMotion } from '../viewer/stage.js';

// onViewChange() after a person changed how the walk is shown (the session keeps it).
// pausedNote: the line over the view that says the walker waits for Play (reduced motion).
export function wireAvatarControls(stage, { panel, transport, pausedNote, onPointJoints = () => {}, onViewChange = () => {} }) {
  const $ = parts(panel, transport);
  panel.addEventListener('change', () => onViewChange());
  panel.addEventListener('click', (event) => event.target.closest('button[data-view]') && onViewChange());
  // Point-light joints: one checkbox per point of the skeleton shown; the choice (joint names) is kept across files.
  const jointList = $('point-joint-list');
  const jointCount = $('point-joint-count');
  const chooseJoints = (names) => {
    stage.setPointOptions({ joints: names });
    onPointJoints(names);
    renderJoints();
  };
  function renderJoints() {
    const choices = stage.pointJointChoices();
    if (!choices) {
      jointList.replaceChildren();
      jointCount.textContent = '';
      return;
    }
    const selected = new Set(choices.selected);
    jointList.replaceChildren(...choices.names.map((name, i) => {
      const label = document.createElement('label');
      const box = document.createElement('input');
      box.type = 'checkbox';
      box.checked = selected.has(i);
      box.dataset.joint = name;
      box.addEventListener('change', () => {
        chooseJoints([...jointList.querySelectorAll('input:checked')].map((b) => b.dataset.joint));
      });
      label.append(box, document.createTextNode(` ${name}`));
      return label;
    }));
    jointCount.textContent = `(${selected.size} of ${choices.names.length})`;
  }
  $('point-joints-default').addEventListener('click', () => chooseJoints(null));
  for (const radio of panel.querySelectorAll('input[name=display]')) {
    radio.addEventListener('change', () => radio.checked && stage.setMode(radio.value));
  }
  $('dot-size').addEventListener('input', (e) => stage.setPointOptions({ dotSize: Number(e.target.value) }));
  $('dot-lines').addEventListener('change', (e) => stage.setPointOptions({ lines: e.target.checked }));
  for (const button of panel.querySelectorAll('button[data-view]')) {
    button.addEventListener('click', () => stage.setView(button.dataset.view));
  }
  for (const radio of panel.querySelectorAll('input[name=travel]')) {
    radio.addEventListener('change', () => {
      if (radio.checked) stage.inPlace = radio.value === 'in-place';
    });
  }
  const showSpeed = () => { $('speed-label').textContent = `${stage.speed.toFixed(2)}×`; };
  $('speed').addEventListener('input', (e) => {
    stage.setSpeed(Number(e.target.value));
    showSpeed();
  });

  const play = $('play');
  let playedOnce = false;
  const scrubber = $('scrubber');
  const frameLabel = $('frame-label');
  const setPlaying = (playing) => {
    if (!stage.playback) return;
    const stopping = stage.playback.playing && !playing;
    stage.playback.playing = playing;
    play.textContent = playing ? 'Pause' : 'Play';
    play.setAttribute('aria-pressed', String(playing));
    if (playing) {
      playedOnce = true;
      pausedNote.hidden = true;
    }
    // While playing, the stage reports frames at most 15 times a second: show where it stopped.
    if (stopping) stage.onFrame(stage.playback.frame, stage.playback);
  };
  play.addEventListener('click', () => setPlaying(!stage.playback?.playing));
  scrubber.addEventListener('input', () => {
    const frame = Number(scrubber.value);
    setPlaying(false);
    stage.playback?.seek(frame);
  });
  stage.onFrame = (frame, playback) => {
    if (scrubber.value !== String(frame)) scrubber.value = String(frame);
    frameLabel.textContent = `${frame + 1} / ${playback.frameCount}`;
  };
  return {
    /** Joints with dots by name (null = default), e.g. from a saved session or a share link. */
    setPointJoints(names) {
      stage.setPointOptions({ joints: names });
      renderJoints();
    },
    /** Call after the stage got a new motion to play. */
    motionChanged() {
      renderJoints();
      const playback = stage.playback;
      scrubber.max = String(playback.frameCount - 1);
      scrubber.disabled = false;
      play.disabled = false;
      // Not yet played because the system asks for reduced motion: say why the walker stands still.
      if (!playback.playing && !playedOnce) pausedNote.hidden = !prefersReducedMotion();
      setPlaying(playback.playing);
    },
    /** Nothing to play: the transport goes back to its empty state. */
    motionCleared() {
      renderJoints();
      scrubber.value = '0';
      scrubber.max = '0';
      scrubber.disabled = true;
      play.disabled = true;
      frameLabel.textContent = '0 / 0';
    },
    /** Shows the stage's view state (after stage.applyViewState) in the controls. */
    showViewState() {
      const { mode, inPlace, speed, dotSize, lines } = stage.viewState();
      panel.querySelector(`input[name=display][value="${mode}"]`).checked = true;
      panel.querySelector(`input[name=travel][value="${inPlace ? 'in-place' : 'travel'}"]`).checked = true;
      $('dot-size').value = String(dotSize);
      $('dot-lines').checked = lines;
      $('speed').value = String(speed);
      showSpeed();
      renderJoints();
    },
  };
}
