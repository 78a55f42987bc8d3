// Playback of the trial on screen: the current frame, play and pause at the trial's rate times the speed, the
// scrubber, the step buttons and the keys (space plays/pauses, ←/→ one frame, Shift ten, Home/End the ends; not
// while typing). What a frame shows is the views' business: they get it through `onFrame(frame)`.
//
// `state` is the page's plain state object: this module reads frames, summary (rate, firstFrame) and writes frame,
// playing, speed and playback (the page's own work per animation frame: frames, totalMs, maxMs).
export function createPlayback({ state, elements, onFrame }) {
  const { play: playButton, back, forward, scrub, speed, readout } = elements;
  let lastTick = 0, carry = 0;

  function setFrame(f) {
    if (!state.frames) return;
    const frame = Math.max(0, Math.min(state.frames - 1, Math.round(f)));
    state.frame = frame;
    scrub.value = String(frame);
    const s = state.summary;
    const t = frame / (s.rate || 1);
    readout.textContent = `frame ${frame + (s.firstFrame || 0)} (${frame + 1}/${s.frames}) · ${t.toFixed(3)} s`;
    onFrame(frame);
  }

  function tick(now) {
    if (!state.playing) return;
    const dt = lastTick ? now - lastTick : 0;
    lastTick = now;
    const t0 = performance.now();
    carry += (dt / 1000) * (state.summary.rate || 100) * state.speed;
    const adv = Math.floor(carry);
    carry -= adv;
    if (adv > 0) setFrame((state.frame + adv) % state.frames);
    const work = performance.now() - t0;
    state.playback.frames++;
    state.playback.totalMs += work;
    state.playback.maxMs = Math.max(state.playback.maxMs, work);
    requestAnimationFrame(tick);
  }

  function play() {
    if (!state.frames || state.playing) return;
    state.playing = true;
    lastTick = 0; carry = 0;
    playButton.textContent = '❚❚';
    requestAnimationFrame(tick);
  }

  function stop() {
    state.playing = false;
    playButton.textContent = '▶';
  }

  function toggle() { if (state.playing) stop(); else play(); }

  playButton.addEventListener('click', toggle);
  back.addEventListener('click', () => { stop(); setFrame(state.frame - 1); });
  forward.addEventListener('click', () => { stop(); setFrame(state.frame + 1); });
  scrub.addEventListener('input', (e) => { stop(); setFrame(Number(e.target.value)); });
  speed.addEventListener('change', (e) => { state.speed = Number(e.target.value); });

  window.addEventListener('keydown', (e) => {
    const t = e.target;
    const typing = t && (t.tagName === 'INPUT' && t.type !== 'range' && t.type !== 'checkbox' || t.tagName === 'SELECT' || t.tagName === 'TEXTAREA');
    if (typing || e.ctrlKey || e.metaKey || e.altKey || !state.frames) return;
    // Space on a focused button, checkbox or section heading activates it, as everywhere else.
    const activates = t && (t.tagName === 'BUTTON' || t.tagName === 'SUMMARY' || t.type === 'checkbox' || t.classList?.contains('button'));
    const step = e.shiftKey ? 10 : 1;
    if (e.key === ' ' || e.code === 'Space') { if (!activates) { e.preventDefault(); toggle(); } }
    else if (e.key === 'ArrowRight') { e.preventDefault(); stop(); setFrame(state.frame + step); }
    else if (e.key === 'ArrowLeft') { e.preventDefault(); stop(); setFrame(state.frame - step); }
    else if (e.key === 'Home') { e.preventDefault(); stop(); setFrame(0); }
    else if (e.key === 'End') { e.preventDefault(); stop(); setFrame(state.frames - 1); }
  });

  return { setFrame, play, stop, toggle };
}
