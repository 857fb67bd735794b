// Schemas as pydantic 2 writes them (copied from model_json_schema() output), for the form tests.

// The particle's spec schema, as GET /api/tasks serves it.
export const PARTICLE_SCHEMA = {
  additionalProperties: false,
  description: 'A 1D particle from `start` to `end` in `duration`, minimizing the sum of squared forces.',
  properties: {
    kind: { const: 'particle', title: 'Kind', type: 'string' },
    mass: { default: 1.0, description: 'particle mass (kg)', exclusiveMinimum: 0, maximum: 1000000.0, title: 'Mass', type: 'number' },
    start: { default: 0.0, description: 'position A at t = 0 (m)', maximum: 10000.0, minimum: -10000.0, title: 'Start', type: 'number' },
    end: { default: 1.0, description: 'position B at t = duration (m)', maximum: 10000.0, minimum: -10000.0, title: 'End', type: 'number' },
    duration: { default: 1.0, description: 'time to go from A to B (s)', exclusiveMinimum: 0, title: 'Duration', type: 'number' },
    steps: { default: 100, description: 'number of time samples n', minimum: 3, title: 'Steps', type: 'integer' },
    rest_at_ends: { default: true, description: 'zero velocity at both ends', title: 'Rest At Ends', type: 'boolean' },
    gravity: { default: 0.0, description: 'acceleration of gravity along the axis (m/s^2)', maximum: 1000.0, minimum: -1000.0, title: 'Gravity', type: 'number' },
    solver: { default: 'ipopt', description: 'optimizer', enum: ['ipopt', 'seed-sqp'], title: 'Solver', type: 'string' },
    max_force: { anyOf: [{ exclusiveMinimum: 0, type: 'number' }, { type: 'null' }], default: null, description: 'bound on |f_i| (N); ipopt only', title: 'Max Force' },
  },
  required: ['kind'],
  title: 'ParticleSpec',
  type: 'object',
};

// A jump-like spec with every shape the form handles: $defs/$ref, an enum by $ref, anyOf with
// null around a $ref, a list of objects with nullable durations, keyframes with dict poses, a
// list of numbers, a tuple, an integer with bounds, a union the form leaves to JSON.
export const HOP_SCHEMA = {
  $defs: {
    Key: {
      properties: {
        time: { description: 's', minimum: 0, title: 'Time', type: 'number' },
        pose: { additionalProperties: { type: 'number' }, description: 'coordinate -> value (rad)', title: 'Pose', type: 'object', 'x-coordinates': 'q' },
      },
      required: ['time'],
      title: 'Key',
      type: 'object',
    },
    Mode: { enum: ['a', 'b'], title: 'Mode', type: 'string' },
    Phase: {
      properties: {
        name: { enum: ['stance', 'flight'], title: 'Name', type: 'string' },
        duration: { anyOf: [{ exclusiveMinimum: 0, maximum: 2, type: 'number' }, { type: 'null' }], default: 0.3, description: 's', title: 'Duration' },
      },
      required: ['name'],
      title: 'Phase',
      type: 'object',
    },
    Target: {
      properties: {
        x: { description: 'landing x (m)', maximum: 3, minimum: -3, title: 'X', type: 'number' },
        y: { default: 0.0, title: 'Y', type: 'number' },
      },
      required: ['x'],
      title: 'Target',
      type: 'object',
    },
  },
  properties: {
    kind: { const: 'hop', title: 'Kind', type: 'string' },
    model: { anyOf: [{ type: 'string' }, { type: 'object' }], default: 'luxo', title: 'Model' },
    target: { $ref: '#/$defs/Target' },
    phases: { items: { $ref: '#/$defs/Phase' }, minItems: 1, title: 'Phases', type: 'array' },
    keyframes: { default: [], items: { $ref: '#/$defs/Key' }, title: 'Keyframes', type: 'array' },
    weights: { default: [1.0, 2.0], items: { type: 'number' }, title: 'Weights', type: 'array' },
    origin: { default: [0, 0, 0], maxItems: 3, minItems: 3, prefixItems: [{ title: 'x', type: 'number' }, { title: 'y', type: 'number' }, { title: 'z', type: 'number' }], title: 'Origin', type: 'array' },
    mode: { $ref: '#/$defs/Mode', default: 'a' },
    obstacle: { anyOf: [{ $ref: '#/$defs/Target' }, { type: 'null' }], default: null },
    warm_start: { anyOf: [{ type: 'string' }, { type: 'null' }], default: null, title: 'Warm Start' },
    n: { default: 3, maximum: 10, minimum: 1, title: 'N', type: 'integer' },
  },
  required: ['kind', 'target'],
  title: 'HopSpec',
  type: 'object',
};
