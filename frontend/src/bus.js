// One event bus for the whole page: areas of the screen never call each other directly,
// so a new area (a second plot, a pose slider) plugs in by listening, not by editing others.
//
// Events in use (name: payload):
//   spec-changed: {spec, reason}        the current spec was replaced (edit, undo, load)
//   solve-requested: {spec}             someone wants the current spec solved
//   job: job                            the current job changed (submitted, progress, finished); before
//                                       the server answers a Solve {id: null, status: 'submitting' |
//                                       'rejected' | 'failed'}, and {id: null, status: 'idle'} when a
//                                       kind picked has no result
//   spec-errors: {message, detail}      the server (or JSON parsing) rejected the spec
//   motion: {motion, job}               a new Motion to play, and the job it came from
//   time: t                             the playhead moved (seconds)
//   playing: bool                       play / pause
//   handle-drag: {name, position}       a handle is being dragged (not yet committed)
//   job-finished: job                   a job reached a final status
//   compare: {motion, job} | null       the motion shown beside / as a ghost of the current one
//   model-detail: model | null          the full model of the current motion (GET /api/models/{name})
//   settings: settings                  playback settings changed (speed, loop)
//   window: {enabled, window}           spacetime windows offered or not; the selected one ({t0, t1} | null)
//   ghosts: settings.ghosts             a ghost of a composed motion was shown or hidden
//   error: {code, message}              something to tell in the status strip
//   stale: bool                         the motion on screen is not of the spec's kind (hidden, greyed)
//   hold: bool                          Hold switched on or off (session.setHold)
//   side-tab: name                      the side panel's tab shown (task, results, jobs, view)
//   open-spec: {spec, label}            make this the current spec, as one undoable edit (a tuned spec)

export function createBus() {
  const listeners = new Map();
  return {
    on(name, fn) {
      if (!listeners.has(name)) listeners.set(name, new Set());
      listeners.get(name).add(fn);
      return () => listeners.get(name).delete(fn);
    },
    emit(name, payload) {
      for (const fn of listeners.get(name) ?? []) fn(payload);
    },
  };
}
