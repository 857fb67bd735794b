openapi: 3.1.0
info:
  title: physanim
  description: 'Control of physically-based animation: submit a task as JSON, follow the job, fetch the
    Motion.'
  version: 0.1.0
paths:
  /api/health:
    get:
      tags:
      - health
      summary: Health
      operationId: health-get
      responses:
        '200':
          description: Successful Response
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/HealthPublic'
        '503':
          description: 'degraded: the job store, Redis or every worker is down (`problems` names it)'
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/HealthPublic'
  /api/jobs:
    post:
      tags:
      - jobs
      summary: Create Job
      description: Queue a task; its spec's `kind` says which. The job belongs to the key's owner.
      operationId: jobs-create
      security:
      - HTTPBearer: []
      - APIKeyHeader: []
      parameters:
      - name: priority
        in: query
        required: false
        schema:
          anyOf:
          - enum:
            - interactive
            - batch
            type: string
          - type: 'null'
          description: 'interactive: a short job a person waits for; it starts before batch jobs, in slots
            of its own, and is stopped past PHYSANIM_INTERACTIVE_TIMEOUT_S (120 s). batch: no such limit.
            Default: interactive where the spec is surely short (a particle of at most 5000 steps), else
            batch'
          title: Priority
        description: 'interactive: a short job a person waits for; it starts before batch jobs, in slots
          of its own, and is stopped past PHYSANIM_INTERACTIVE_TIMEOUT_S (120 s). batch: no such limit.
          Default: interactive where the spec is surely short (a particle of at most 5000 steps), else
          batch'
      requestBody:
        content:
          application/json:
            schema:
              oneOf:
              - $ref: '#/components/schemas/ParticleSpec'
              - $ref: '#/components/schemas/SimulateSpec'
              - $ref: '#/components/schemas/InverseSpec'
              - $ref: '#/components/schemas/HybridSpec'
              - $ref: '#/components/schemas/TrackingSpec'
              - $ref: '#/components/schemas/TuneSpec'
              - $ref: '#/components/schemas/LocomotionSpec'
              - $ref: '#/components/schemas/ControlGraphSpec'
              - $ref: '#/components/schemas/SanSpec'
              - $ref: '#/components/schemas/FishSpec'
              - $ref: '#/components/schemas/FishBehaviourSpec'
              - $ref: '#/components/schemas/SpacetimeSpec'
              - $ref: '#/components/schemas/JumpSpec'
              - $ref: '#/components/schemas/TransitionSpec'
              title: Spec
              discriminator:
                propertyName: kind
                mapping:
                  particle: '#/components/schemas/ParticleSpec'
                  simulate: '#/components/schemas/SimulateSpec'
                  inverse: '#/components/schemas/InverseSpec'
                  hybrid: '#/components/schemas/HybridSpec'
                  tracking: '#/components/schemas/TrackingSpec'
                  tune: '#/components/schemas/TuneSpec'
                  locomotion: '#/components/schemas/LocomotionSpec'
                  control_graph: '#/components/schemas/ControlGraphSpec'
                  san: '#/components/schemas/SanSpec'
                  fish: '#/components/schemas/FishSpec'
                  fish_behaviour: '#/components/schemas/FishBehaviourSpec'
                  spacetime: '#/components/schemas/SpacetimeSpec'
                  jump: '#/components/schemas/JumpSpec'
                  transition: '#/components/schemas/TransitionSpec'
        required: true
      responses:
        '202':
          description: Successful Response
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/JobPublic'
        '503':
          description: the job store or the queue is unavailable; Retry-After says when to try again (s)
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorPublic'
        '401':
          description: no API key where the server needs one, or a key it does not know
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorPublic'
        '413':
          description: the body is over the server's size limit (PHYSANIM_MAX_BODY_BYTES, 32 MiB by default)
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorPublic'
        '422':
          description: the spec is invalid
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ValidationErrorPublic'
        '429':
          description: over the owner's submission rate or its number of unfinished jobs; Retry-After
            says when to try again (s)
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorPublic'
    get:
      tags:
      - jobs
      summary: List Jobs
      description: 'Jobs, newest first: the key owner''s own (an admin''s or the open server''s list:
        every job).'
      operationId: jobs-list
      security:
      - HTTPBearer: []
      - APIKeyHeader: []
      parameters:
      - name: offset
        in: query
        required: false
        schema:
          type: integer
          maximum: 1000000000
          minimum: 0
          default: 0
          title: Offset
      - name: limit
        in: query
        required: false
        schema:
          type: integer
          maximum: 100
          minimum: 1
          default: 20
          title: Limit
      responses:
        '200':
          description: Successful Response
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/JobsPublic'
        '503':
          description: the job store or the queue is unavailable; Retry-After says when to try again (s)
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorPublic'
        '401':
          description: no API key where the server needs one, or a key it does not know
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorPublic'
        '422':
          description: Validation Error
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/HTTPValidationError'
  /api/jobs/{job_id}:
    get:
      tags:
      - jobs
      summary: Get Job
      operationId: jobs-get
      security:
      - HTTPBearer: []
      - APIKeyHeader: []
      parameters:
      - name: job_id
        in: path
        required: true
        schema:
          type: string
          title: Job Id
      responses:
        '200':
          description: Successful Response
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/JobPublic'
        '404':
          description: no such job (or another owner's)
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorPublic'
        '503':
          description: the job store or the queue is unavailable; Retry-After says when to try again (s)
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorPublic'
        '401':
          description: no API key where the server needs one, or a key it does not know
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorPublic'
        '422':
          description: Validation Error
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/HTTPValidationError'
  /api/jobs/{job_id}/cancel:
    post:
      tags:
      - jobs
      summary: Cancel Job
      description: Cancel a queued job at once, or stop a running one (stop flag, then kill after a grace
        period).
      operationId: jobs-cancel
      security:
      - HTTPBearer: []
      - APIKeyHeader: []
      parameters:
      - name: job_id
        in: path
        required: true
        schema:
          type: string
          title: Job Id
      responses:
        '200':
          description: Successful Response
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/JobPublic'
        '404':
          description: no such job (or another owner's)
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorPublic'
        '503':
          description: the job store or the queue is unavailable; Retry-After says when to try again (s)
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorPublic'
        '401':
          description: no API key where the server needs one, or a key it does not know
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorPublic'
        '409':
          description: already finished
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorPublic'
        '422':
          description: Validation Error
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/HTTPValidationError'
  /api/jobs/{job_id}/events:
    get:
      tags:
      - jobs
      summary: Job Events
      description: 'Server-sent events: `job` with the job when its status changes while it is unfinished
        (queued, then

        running: a job builds its solver before its first progress), one `progress` per solver iteration,
        while a

        spacetime solve runs (kinds solved by IPOPT through spacetime/solve.py: spacetime, jump, transition...)
        an

        `iterate` every few iterations, then `status` with the final job. An `iterate` is the solver''s
        current

        motion: `{"iteration": k, "times": [s, ...], "coordinates": {name: [value at each time, ...]}}`,
        at the

        samples the result will have (each time once; m or rad, rounded to 1e-5), no forces. It is sent
        every

        PHYSANIM_ITERATE_EVERY iterations (2), at most one per PHYSANIM_ITERATE_INTERVAL_S (0.2 s); the
        store

        keeps only the latest while the job runs (a stream joining late gets that one), and none once
        it has

        finished: the result replaces it. Pushed as they happen: the stream waits for word of a change

        (jobs/signals.py), it does not poll.'
      operationId: jobs-events
      security:
      - HTTPBearer: []
      - APIKeyHeader: []
      parameters:
      - name: job_id
        in: path
        required: true
        schema:
          type: string
          title: Job Id
      - name: last-event-id
        in: header
        required: false
        schema:
          anyOf:
          - type: string
          - type: 'null'
          title: Last-Event-Id
      responses:
        '200':
          description: 'a `job` event whenever an unfinished job''s status changes (queued, running),
            `progress` events, `iterate` events while a spacetime solve runs (`{"iteration", "times",
            "coordinates": {name: [...]}}`: the solver''s current motion at the result''s sample times,
            every few iterations; only the latest is kept, and none after the job), then one `status`
            event'
          content:
            application/json:
              schema: {}
            text/event-stream: {}
        '429':
          description: the owner holds as many open event streams as it may (PHYSANIM_MAX_EVENT_STREAMS);
            Retry-After says when to try again (s)
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorPublic'
        '404':
          description: no such job (or another owner's)
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorPublic'
        '503':
          description: the job store or the queue is unavailable; Retry-After says when to try again (s)
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorPublic'
        '401':
          description: no API key where the server needs one, or a key it does not know
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorPublic'
        '422':
          description: Validation Error
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/HTTPValidationError'
  /api/jobs/{job_id}/result:
    get:
      tags:
      - jobs
      summary: Job Result
      description: 'The Motion of a finished job (also of an infeasible one: its last iterate).'
      operationId: jobs-result
      security:
      - HTTPBearer: []
      - APIKeyHeader: []
      parameters:
      - name: job_id
        in: path
        required: true
        schema:
          type: string
          title: Job Id
      - name: format
        in: query
        required: false
        schema:
          enum:
          - json
          - packed
          - csv
          - bvh
          - gltf
          - glb
          type: string
          description: 'json: the Motion as stored; packed: its number series as binary arrays; or an
            export format as a file: csv: CSV (text/csv; charset=utf-8), bvh: BVH (application/x-bvh),
            gltf: GLTF (model/gltf+json), glb: GLB (model/gltf-binary)'
          default: json
          title: Format
        description: 'json: the Motion as stored; packed: its number series as binary arrays; or an export
          format as a file: csv: CSV (text/csv; charset=utf-8), bvh: BVH (application/x-bvh), gltf: GLTF
          (model/gltf+json), glb: GLB (model/gltf-binary)'
      responses:
        '200':
          description: 'the Motion (JSON), packed with format=packed, or a download in an export format
            (csv: CSV (text/csv; charset=utf-8), bvh: BVH (application/x-bvh), gltf: GLTF (model/gltf+json),
            glb: GLB (model/gltf-binary))'
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Motion'
            application/vnd.physanim.motion-packed: {}
            text/csv; charset=utf-8: {}
            application/x-bvh: {}
            model/gltf+json: {}
            model/gltf-binary: {}
        '401':
          description: no API key where the server needs one, or an unknown key
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorPublic'
        '503':
          description: the job store is unavailable; Retry-After says when to try again
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorPublic'
        '404':
          description: no such job (or another owner's), or it finished without a result
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorPublic'
        '409':
          description: not finished yet
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorPublic'
        '422':
          description: 'an unknown format, or a motion this format cannot hold (format=bvh of a task without
            an articulated model: it has no skeleton)'
  /api/tasks:
    get:
      tags:
      - tasks
      summary: List Tasks
      description: Every task kind, with its spec's JSON schema (for forms that edit a spec).
      operationId: tasks-list
      responses:
        '200':
          description: Successful Response
          content:
            application/json:
              schema:
                items:
                  $ref: '#/components/schemas/TaskKind'
                type: array
                title: Response Tasks-List
  /api/tasks/{kind}:
    get:
      tags:
      - tasks
      summary: Get Task
      description: One task kind, with its spec's JSON schema.
      operationId: tasks-get
      parameters:
      - name: kind
        in: path
        required: true
        schema:
          type: string
          title: Kind
      responses:
        '200':
          description: Successful Response
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/TaskKind'
        '404':
          description: no task kind of that name
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorPublic'
        '422':
          description: Validation Error
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/HTTPValidationError'
  /api/models:
    get:
      tags:
      - models
      summary: List All Models
      description: Every built-in model, then every stored one, in brief; a spec's `model` may name any
        of them.
      operationId: models-list
      responses:
        '200':
          description: Successful Response
          content:
            application/json:
              schema:
                items:
                  $ref: '#/components/schemas/ModelSummary'
                type: array
                title: Response Models-List
    post:
      tags:
      - models
      summary: Import Model
      description: Import an MJCF or URDF file and store the model under its name, usable by name in every
        task.
      operationId: models-import
      requestBody:
        content:
          application/json:
            schema:
              $ref: '#/components/schemas/ModelImport'
        required: true
      responses:
        '201':
          description: Successful Response
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ModelImported'
        '401':
          description: no API key where the server needs one, or a key it does not know
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorPublic'
        '409':
          description: the name is taken
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorPublic'
        '413':
          description: the file is over 2 MB
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorPublic'
        '422':
          description: 'the file cannot be imported: where and why'
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ValidationErrorPublic'
      security:
      - HTTPBearer: []
      - APIKeyHeader: []
  /api/models/file:
    post:
      tags:
      - models
      summary: Import Model File
      description: Import an uploaded MJCF or URDF file (a form with the file), as POST /api/models does
        with its text.
      operationId: models-import-file
      requestBody:
        content:
          multipart/form-data:
            schema:
              $ref: '#/components/schemas/Body_models-import-file'
        required: true
      responses:
        '201':
          description: Successful Response
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ModelImported'
        '401':
          description: no API key where the server needs one, or a key it does not know
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorPublic'
        '409':
          description: the name is taken
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorPublic'
        '413':
          description: the file is over 2 MB
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorPublic'
        '422':
          description: 'the file cannot be imported: where and why'
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ValidationErrorPublic'
      security:
      - HTTPBearer: []
      - APIKeyHeader: []
  /api/models/{name}:
    get:
      tags:
      - models
      summary: Get Model
      description: 'The whole model: bodies, joints, masses, inertias, contact points, actuators, display
        geometry.'
      operationId: models-get
      parameters:
      - name: name
        in: path
        required: true
        schema:
          type: string
          title: Name
      responses:
        '200':
          description: Successful Response
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Model'
        '404':
          description: no built-in or stored model of that name
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorPublic'
        '422':
          description: Validation Error
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/HTTPValidationError'
  /api/models/{name}/coordinates:
    get:
      tags:
      - models
      summary: Get Model Coordinates
      description: 'Each coordinate and velocity by name, in order: its joint, kind, unit, range and neutral
        value (what a

        state''s fields and sliders show).'
      operationId: models-coordinates
      parameters:
      - name: name
        in: path
        required: true
        schema:
          type: string
          title: Name
      responses:
        '200':
          description: Successful Response
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ModelCoordinates'
        '404':
          description: no built-in or stored model of that name
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorPublic'
        '422':
          description: Validation Error
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/HTTPValidationError'
  /api/models/{name}/mjcf:
    get:
      tags:
      - models
      summary: Get Model Mjcf
      description: The model exported as MJCF, MuJoCo's format (see docs/dynamics.md for what carries
        over).
      operationId: models-mjcf
      parameters:
      - name: name
        in: path
        required: true
        schema:
          type: string
          title: Name
      responses:
        '200':
          description: the model as MJCF (MuJoCo XML)
          content:
            application/xml: {}
        '404':
          description: no built-in or stored model of that name
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorPublic'
        '422':
          description: Validation Error
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/HTTPValidationError'
  /api/bodies:
    get:
      tags:
      - models
      summary: List Builtin Bodies
      description: Every built-in mass-spring body, in brief; a fish spec's `body` may name any of them.
      operationId: bodies-list
      responses:
        '200':
          description: Successful Response
          content:
            application/json:
              schema:
                items:
                  $ref: '#/components/schemas/BodySummary'
                type: array
                title: Response Bodies-List
  /api/bodies/{name}:
    get:
      tags:
      - models
      summary: Get Body
      description: 'The whole body: nodes, springs, muscles, faces (a spec may give an edited copy inline).'
      operationId: bodies-get
      parameters:
      - name: name
        in: path
        required: true
        schema:
          type: string
          title: Name
      responses:
        '200':
          description: Successful Response
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/MassSpringBody'
        '404':
          description: no built-in mass-spring body of that name
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorPublic'
        '422':
          description: Validation Error
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/HTTPValidationError'
  /api/graphs:
    get:
      tags:
      - graphs
      summary: List Graph Presets
      description: Every graph preset, in brief; a `control_graph` spec's `graph` may name any of them.
      operationId: graphs-list
      responses:
        '200':
          description: Successful Response
          content:
            application/json:
              schema:
                items:
                  $ref: '#/components/schemas/GraphSummary'
                type: array
                title: Response Graphs-List
  /api/graphs/{name}:
    get:
      tags:
      - graphs
      summary: Get Graph Preset
      description: 'The preset''s graph inline (a copy: editing it and sending it back as `graph` runs
        the edited graph).'
      operationId: graphs-get
      parameters:
      - name: name
        in: path
        required: true
        schema:
          type: string
          title: Name
      responses:
        '200':
          description: Successful Response
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/GraphPreset'
        '404':
          description: no graph preset of that name
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorPublic'
        '422':
          description: Validation Error
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/HTTPValidationError'
components:
  schemas:
    Actuator:
      properties:
        name:
          type: string
          maxLength: 64
          minLength: 1
          pattern: ^[A-Za-z_][A-Za-z0-9_.-]*$
          title: Name
        joint:
          type: string
          maxLength: 64
          minLength: 1
          pattern: ^[A-Za-z_][A-Za-z0-9_.-]*$
          title: Joint
          description: name of the joint it drives
        dof:
          type: integer
          maximum: 5.0
          minimum: 0.0
          title: Dof
          description: which DOF of a multi-DOF joint (0 for revolute and prismatic)
          default: 0
        gear:
          type: number
          maximum: 1000.0
          minimum: -1000.0
          title: Gear
          description: joint force per unit of control (dimensionless)
          default: 1.0
        lower:
          type: number
          maximum: 0.0
          minimum: -1000000.0
          title: Lower
          description: lowest control (N m or N, before the gear)
          default: -1000.0
        upper:
          type: number
          maximum: 1000000.0
          minimum: 0.0
          title: Upper
          description: highest control (N m or N, before the gear)
          default: 1000.0
      additionalProperties: false
      type: object
      required:
      - name
      - joint
      title: Actuator
      description: 'A motor on one degree of freedom: joint force = gear * clip(control, lower, upper).'
    Anchor:
      properties:
        object:
          type: string
          maxLength: 32
          minLength: 1
          pattern: ^[A-Za-z_][A-Za-z0-9_]*$
          title: Object
        body:
          anyOf:
          - type: string
          - type: 'null'
          title: Body
          description: body of a figure; a particle's is its mass
        point:
          prefixItems:
          - type: number
            title: x
          - type: number
            title: y
          - type: number
            title: z
          type: array
          maxItems: 3
          minItems: 3
          title: Point
          description: in the body's frame (m)
          default:
          - 0.0
          - 0.0
          - 0.0
      additionalProperties: false
      type: object
      required:
      - object
      title: Anchor
    AngleSensor:
      properties:
        type:
          type: string
          const: angle
          title: Type
        joint:
          type: string
          title: Joint
          description: a 1-DOF joint of the model
        above:
          anyOf:
          - type: number
            maximum: 6.3
            minimum: -6.3
            description: rad
          - type: 'null'
          title: Above
        below:
          anyOf:
          - type: number
            maximum: 6.3
            minimum: -6.3
            description: rad
          - type: 'null'
          title: Below
      additionalProperties: false
      type: object
      required:
      - type
      - joint
      title: AngleSensor
      description: 1 while the joint's angle is above `above` (or below `below`).
    Attach:
      properties:
        type:
          type: string
          const: attach
          title: Type
        a:
          $ref: '#/components/schemas/Anchor'
        b:
          $ref: '#/components/schemas/Anchor'
        stiffness:
          type: number
          maximum: 10000000.0
          minimum: 0.0
          title: Stiffness
          description: N/m
          default: 5000.0
        damping:
          type: number
          maximum: 100000.0
          minimum: 0.0
          title: Damping
          description: N s/m
          default: 100.0
      additionalProperties: false
      type: object
      required:
      - type
      - a
      - b
      title: Attach
    Attitude:
      properties:
        type:
          type: string
          const: attitude
          title: Type
        body:
          type: string
          title: Body
        joint:
          type: string
          title: Joint
        compensate:
          items:
            type: string
          type: array
          title: Compensate
          description: 'other joints on the same body, e.g. the swing hip: their torques are taken off
            (SIMBICON''s stance hip)'
        target:
          anyOf:
          - type: number
          - type: string
          title: Target
          description: world pitch (rad)
          default: 0.0
        kp:
          anyOf:
          - type: number
          - type: string
          title: Kp
          description: N m/rad
          default: 300.0
        kd:
          anyOf:
          - type: number
          - type: string
          title: Kd
          description: N m s/rad
          default: 30.0
      additionalProperties: false
      type: object
      required:
      - type
      - body
      - joint
      title: Attitude
      description: 'A servo of a body''s world pitch, tau_b = kp (target - pitch) - kd pitch_rate, applied
        through `joint`

        (whose parent is that body) as its reaction: tau_joint = -tau_b - the torques of `compensate`.'
    Attitude3D:
      properties:
        type:
          type: string
          const: attitude_3d
          title: Type
        body:
          type: string
          title: Body
        joint:
          type: string
          title: Joint
        compensate:
          items:
            type: string
          type: array
          title: Compensate
          description: 'other joints on the same body (ball or 1-DOF), e.g. the swing hip and the waist:
            their torques are taken off'
        target:
          $ref: '#/components/schemas/BallTarget'
          description: the body's lean in the heading frame
        heading:
          anyOf:
          - type: number
          - type: string
          - type: 'null'
          title: Heading
          description: desired yaw (rad, about y; 0 faces +x)
        kp:
          anyOf:
          - type: number
          - type: string
          title: Kp
          description: N m/rad
          default: 300.0
        kd:
          anyOf:
          - type: number
          - type: string
          title: Kd
          description: N m s/rad
          default: 30.0
      additionalProperties: false
      type: object
      required:
      - type
      - body
      - joint
      title: Attitude3D
      description: 'A 3D servo of a body''s orientation in the heading frame, tau_b = kp log(R_b^T R_d)
        - kd omega_b (world),

        applied through the ball `joint` (whose parent is that body) as its reaction: tau_joint = -tau_b
        - the torques

        of `compensate` (3-vectors; SIMBICON''s stance hip: -tau_torso - tau_swing_hip). `heading` (a
        value, so a

        command can change it) is the desired yaw: the heading servo that turns the figure; without it
        the yaw is

        left free (the frame is the body''s current heading).'
    Balance:
      properties:
        cd:
          anyOf:
          - type: number
          - type: string
          title: Cd
          description: gain on the distance d (rad/m)
          default: 0.0
        cv:
          anyOf:
          - type: number
          - type: string
          title: Cv
          description: gain on the velocity v (rad s/m)
          default: 0.0
        reference:
          type: string
          title: Reference
          description: the body whose frame origin d is measured from (the stance foot)
      additionalProperties: false
      type: object
      required:
      - reference
      title: Balance
      description: 'SIMBICON''s balance feedback, added to a PD target: cd d + cv v, with d = com_x -
        x(reference)

        (the horizontal distance from the stance ankle to the centre of mass, m) and v = com_vx (m/s).'
    Balance3D:
      properties:
        cd:
          anyOf:
          - type: number
          - type: string
          title: Cd
          description: sagittal gain on d_x (rad/m)
          default: 0.0
        cv:
          anyOf:
          - type: number
          - type: string
          title: Cv
          description: sagittal gain on v_x (rad s/m)
          default: 0.0
        cd_coronal:
          anyOf:
          - type: number
          - type: string
          title: Cd Coronal
          description: coronal gain on d_z (rad/m)
          default: 0.0
        cv_coronal:
          anyOf:
          - type: number
          - type: string
          title: Cv Coronal
          description: coronal gain on v_z (rad s/m)
          default: 0.0
        reference:
          type: string
          title: Reference
          description: the body whose frame origin d is measured from (the stance foot)
        limit:
          anyOf:
          - type: number
          - type: string
          title: Limit
          description: 'each plane''s feedback term clipped to +-limit (rad): a leg swung far out lifts
            its foot off the floor instead of catching the fall'
          default: 1.0
      additionalProperties: false
      type: object
      required:
      - reference
      title: Balance3D
      description: 'SIMBICON''s balance feedback in both planes, added to a ball_pd target: sagittal +
        cd d_x + cv v_x and

        coronal - (cd_coronal d_z + cv_coronal v_z), with d the centre of mass less the reference body''s
        frame

        origin (the stance ankle) and v the centre of mass''s velocity, both in the heading frame (x forward,
        z to the

        right). The coronal term is subtracted because a positive coronal angle swings a leg toward -z:
        with

        positive gains the swing foot goes where the centre of mass is going, in both planes.'
    BallPD:
      properties:
        type:
          type: string
          const: ball_pd
          title: Type
        joint:
          type: string
          title: Joint
        target:
          $ref: '#/components/schemas/BallTarget'
        kp:
          anyOf:
          - type: number
          - type: string
          title: Kp
          description: N m/rad
          default: 300.0
        kd:
          anyOf:
          - type: number
          - type: string
          title: Kd
          description: N m s/rad
          default: 30.0
        frame:
          type: string
          enum:
          - parent
          - heading
          title: Frame
          default: parent
        heading:
          anyOf:
          - type: number
          - type: string
          - type: 'null'
          title: Heading
          description: 'frame heading: the frame''s yaw (rad, about y); default the root body''s current
            yaw'
        balance:
          anyOf:
          - $ref: '#/components/schemas/Balance3D'
          - type: 'null'
      additionalProperties: false
      type: object
      required:
      - type
      - joint
      title: BallPD
      description: 'A PD servo of a ball joint toward a rotation: tau = kp log(R^T R_d) - kd omega (child
        frame, the ball

        joint''s generalized force), R the child body''s rotation in the frame, omega its angular velocity
        relative

        to the frame. frame parent: R is the joint''s own rotation, omega its velocity; frame heading:
        R_d is in the

        heading frame Ry(heading) (default the root body''s current yaw; or the given desired yaw), so
        a swing hip

        holds its thigh against the vertical and the walking direction (SIMBICON).'
    BallTarget:
      properties:
        sagittal:
          anyOf:
          - type: number
          - type: string
          title: Sagittal
          default: 0.0
        coronal:
          anyOf:
          - type: number
          - type: string
          title: Coronal
          default: 0.0
        twist:
          anyOf:
          - type: number
          - type: string
          title: Twist
          default: 0.0
      additionalProperties: false
      type: object
      title: BallTarget
      description: 'A ball joint''s target as three angles (rad): R_d = Rz(sagittal) Rx(coronal) Ry(twist)
        in the frame

        (parent or heading). For a leg hanging along its body''s -y: sagittal swings it forward (about
        z), coronal

        about x (toward -z, the model''s left), twist turns it about its own long axis.'
    Body:
      properties:
        name:
          type: string
          maxLength: 64
          minLength: 1
          pattern: ^[A-Za-z_][A-Za-z0-9_.-]*$
          title: Name
        parent:
          anyOf:
          - type: string
            maxLength: 64
            minLength: 1
            pattern: ^[A-Za-z_][A-Za-z0-9_.-]*$
          - type: 'null'
          title: Parent
          description: parent body's name; none for a body attached to the world
        joint:
          $ref: '#/components/schemas/Joint'
        massless:
          type: boolean
          title: Massless
          description: true for a body with no mass (a rod, a connector)
          default: false
        mass:
          type: number
          maximum: 10000.0
          minimum: 0.0
          title: Mass
          description: mass (kg)
          default: 0.0
        com:
          prefixItems:
          - type: number
            maximum: 100.0
            minimum: -100.0
            title: x
          - type: number
            maximum: 100.0
            minimum: -100.0
            title: y
          - type: number
            maximum: 100.0
            minimum: -100.0
            title: z
          type: array
          maxItems: 3
          minItems: 3
          title: Com
          description: centre of mass in the body frame (m)
          default:
          - 0.0
          - 0.0
          - 0.0
        inertia:
          items:
            type: number
            maximum: 10000.0
            minimum: -10000.0
          type: array
          maxItems: 6
          minItems: 3
          title: Inertia
          description: 'about the centre of mass, body axes (kg m^2): [Ixx, Iyy, Izz] or [Ixx, Iyy, Izz,
            Ixy, Ixz, Iyz]'
        geometry:
          items:
            $ref: '#/components/schemas/Geometry'
          type: array
          maxItems: 16
          title: Geometry
          description: display shapes
        contacts:
          items:
            $ref: '#/components/schemas/ContactPoint'
          type: array
          maxItems: 16
          title: Contacts
      additionalProperties: false
      type: object
      required:
      - name
      - joint
      title: Body
      description: A rigid body and the joint that attaches it to its parent.
    BodyDisplay:
      properties:
        name:
          type: string
          title: Name
        geometry:
          items:
            $ref: '#/components/schemas/Geometry'
          type: array
          title: Geometry
      type: object
      required:
      - name
      - geometry
      title: BodyDisplay
      description: The shapes of one body, as the page needs them.
    BodyPoint:
      properties:
        body:
          type: string
          title: Body
        point:
          prefixItems:
          - type: number
            maximum: 10000.0
            minimum: -10000.0
            title: x
          - type: number
            maximum: 10000.0
            minimum: -10000.0
            title: y
          - type: number
            maximum: 10000.0
            minimum: -10000.0
            title: z
          type: array
          maxItems: 3
          minItems: 3
          title: Point
          description: in the body's frame (m)
          default:
          - 0.0
          - 0.0
          - 0.0
      additionalProperties: false
      type: object
      required:
      - body
      title: BodyPoint
      description: A point fixed in a body (offset in the body's frame, m).
    BodySummary:
      properties:
        name:
          type: string
          title: Name
        description:
          type: string
          title: Description
        nodes:
          type: integer
          title: Nodes
        springs:
          type: integer
          title: Springs
        muscles:
          type: integer
          title: Muscles
        faces:
          type: integer
          title: Faces
        length_m:
          type: number
          title: Length M
          description: rest extent along the swimming axis x
        mass_kg:
          type: number
          title: Mass Kg
      type: object
      required:
      - name
      - description
      - nodes
      - springs
      - muscles
      - faces
      - length_m
      - mass_kg
      title: BodySummary
    BodyTrack:
      properties:
        position:
          items:
            items:
              type: number
            type: array
          type: array
          title: Position
          description: '[[x, y, z], ...] in metres'
        quaternion:
          items:
            items:
              type: number
            type: array
          type: array
          title: Quaternion
          description: '[[w, x, y, z], ...]'
      type: object
      required:
      - position
      - quaternion
      title: BodyTrack
      description: World poses of one body, one row per sample (y up).
    Body_models-import-file:
      properties:
        file:
          type: string
          minLength: 1
          contentMediaType: application/octet-stream
          title: File
          description: an MJCF (.xml) or URDF (.urdf) file, at most 2 MB
        format:
          anyOf:
          - type: string
            enum:
            - mjcf
            - urdf
          - type: 'null'
          title: Format
          description: 'default: urdf for a .urdf file, else mjcf'
        name:
          anyOf:
          - type: string
            maxLength: 64
            minLength: 1
            pattern: ^[A-Za-z_][A-Za-z0-9_.-]*$
          - type: 'null'
          title: Name
          description: 'default: the file''s model name'
        contacts:
          anyOf:
          - type: string
          - type: 'null'
          title: Contacts
          description: 'JSON: contact points by body name, as in POST /api/models'
      type: object
      required:
      - file
      title: Body_models-import-file
    CMASettings:
      properties:
        generations:
          type: integer
          maximum: 1000.0
          minimum: 1.0
          title: Generations
          description: CMA-ES iterations
          default: 20
        population:
          anyOf:
          - type: integer
            maximum: 256.0
            minimum: 2.0
          - type: 'null'
          title: Population
          description: candidates per generation; default 4 + 3 ln(n)
        sigma:
          type: number
          maximum: 1.0
          exclusiveMinimum: 0.0
          title: Sigma
          description: initial step, as a fraction of each range
          default: 0.25
        seed:
          type: integer
          maximum: 2147483647.0
          minimum: 1.0
          title: Seed
          description: 'random seed: same seed, same result'
          default: 1
      additionalProperties: false
      type: object
      title: CMASettings
    ComConstraint:
      properties:
        name:
          anyOf:
          - type: string
            maxLength: 80
          - type: 'null'
          title: Name
          description: name of the constraint in reports
        type:
          type: string
          const: com
          title: Type
        elastic:
          type: boolean
          title: Elastic
          description: may be violated at a cost (then reported as infeasible)
          default: false
        at:
          anyOf:
          - type: string
            maxLength: 80
            minLength: 1
          - type: number
            maximum: 10000.0
            minimum: 0.0
          title: At
        position:
          additionalProperties:
            type: number
            maximum: 10000.0
            minimum: -10000.0
          propertyNames:
            enum:
            - x
            - y
            - z
          type: object
          title: Position
          description: world axis -> coordinate (m)
        velocity:
          additionalProperties:
            type: number
            maximum: 10000.0
            minimum: -10000.0
          propertyNames:
            enum:
            - x
            - y
            - z
          type: object
          title: Velocity
          description: world axis -> velocity (m/s)
      additionalProperties: false
      type: object
      required:
      - type
      - at
      title: ComConstraint
      description: 'The centre of mass: position (m) and/or velocity (m/s) at an event.'
    ContactPoint:
      properties:
        name:
          type: string
          maxLength: 64
          minLength: 1
          pattern: ^[A-Za-z_][A-Za-z0-9_.-]*$
          title: Name
        position:
          prefixItems:
          - type: number
            maximum: 100.0
            minimum: -100.0
            title: x
          - type: number
            maximum: 100.0
            minimum: -100.0
            title: y
          - type: number
            maximum: 100.0
            minimum: -100.0
            title: z
          type: array
          maxItems: 3
          minItems: 3
          title: Position
          description: in the body frame (m)
      additionalProperties: false
      type: object
      required:
      - name
      - position
      title: ContactPoint
      description: A point of a body that can touch the ground (plane y = 0).
    ContactSensor:
      properties:
        type:
          type: string
          const: contact
          title: Type
        point:
          type: string
          title: Point
          description: a contact point of the model
      additionalProperties: false
      type: object
      required:
      - type
      - point
      title: ContactSensor
      description: 1 while the contact point is inside the ground.
    ControlGraphSpec:
      properties:
        kind:
          type: string
          const: control_graph
          title: Kind
        model:
          anyOf:
          - type: string
          - $ref: '#/components/schemas/Model'
          description: 'a built-in model''s name (GET /api/models) or a whole model inline; default: the
            preset''s model when `graph` names a preset'
          default: raibert_hopper
        graph:
          $ref: '#/components/schemas/Graph'
          description: 'the graph inline, or a preset''s name: raibert_hopper, simbicon_walk, biped_run,
            humanoid_walk, humanoid_run, humanoid_walk_run'
        parameters:
          additionalProperties:
            type: number
          type: object
          title: Parameters
          description: override graph numbers by name (see solver_state.parameters of a result for all
            the names)
        initial_state:
          anyOf:
          - type: string
          - type: 'null'
          title: Initial State
          description: the state at t = 0; default the graph's initial
        q0:
          anyOf:
          - additionalProperties:
              type: number
            type: object
          - items:
              type: number
            type: array
          - type: 'null'
          title: Q0
          description: initial coordinates (m, rad); default the preset's own (biped_run), else neutral
          x-coordinates: q
        v0:
          anyOf:
          - additionalProperties:
              type: number
            type: object
          - items:
              type: number
            type: array
          - type: 'null'
          title: V0
          description: initial velocities (m/s, rad/s); default the preset's own (biped_run), else zero
          x-coordinates: v
        pushes:
          items:
            $ref: '#/components/schemas/PushSpec'
          type: array
          maxItems: 16
          title: Pushes
        duration:
          type: number
          exclusiveMinimum: 0.0
          title: Duration
          description: simulated time (s)
          default: 5.0
        dt:
          type: number
          maximum: 0.01
          minimum: 1.0e-05
          title: Dt
          description: time step (s)
          default: 0.001
        integrator:
          type: string
          enum:
          - rk4
          - euler
          title: Integrator
          default: rk4
        ground:
          anyOf:
          - $ref: '#/components/schemas/GroundContact'
          - type: 'null'
          description: ground contact; default the model's own
        output_every:
          anyOf:
          - type: integer
            maximum: 1000000.0
            minimum: 1.0
          - type: 'null'
          title: Output Every
          description: 'keep every k-th step in the Motion (and the last); default: at most 2001 samples'
      additionalProperties: false
      type: object
      required:
      - kind
      - graph
      title: ControlGraphSpec
      description: 'Simulate a figure under a control graph: states with PD, attitude, thrust and foot-placement
        laws.'
      examples:
      - duration: 5.0
        graph: raibert_hopper
        kind: control_graph
        parameters:
          speed: 0.5
        q0:
          base_y: 0.8
    ControlPoints:
      properties:
        times:
          items:
            type: number
          type: array
          title: Times
          description: 's: each control point''s Greville abscissa, phase after phase'
        phase:
          items:
            type: integer
          type: array
          title: Phase
          description: the phase of each control point
        coordinates:
          additionalProperties:
            items:
              type: number
            type: array
          type: object
          title: Coordinates
          description: coordinate name -> each control point's value
      type: object
      required:
      - times
      - phase
      - coordinates
      title: ControlPoints
      description: 'The control points of a control-point (B-spline) spacetime solution: each coordinate
        is, phase by

        phase, a cubic B-spline; its control point j sits on a plot at its Greville abscissa (the mean
        of its

        knots). Dragging one on the page asks the curve to pass through the new value at that time (a
        `pose`

        constraint, a keyframe), and re-solves.'
    Coordinate:
      properties:
        name:
          type: string
          title: Name
        joint:
          type: string
          title: Joint
          description: the joint it belongs to
        kind:
          type: string
          enum:
          - angle
          - length
          - quaternion
          title: Kind
          description: angle, length, or a component of a unit quaternion [w, x, y, z]
        unit:
          type: string
          title: Unit
          description: rad, m, rad/s, m/s; '' for a quaternion component
        lower:
          type: number
          title: Lower
          description: the low end of its range
        upper:
          type: number
          title: Upper
          description: the high end of its range
        limited:
          type: boolean
          title: Limited
          description: 'the range is the joint''s own limits (false: a conventional range)'
        neutral:
          type: number
          title: Neutral
          description: 'its value in the neutral configuration (a quaternion''s w: 1)'
      type: object
      required:
      - name
      - joint
      - kind
      - unit
      - lower
      - upper
      - limited
      - neutral
      title: Coordinate
    DisplayModel:
      properties:
        name:
          type: string
          title: Name
        bodies:
          items:
            $ref: '#/components/schemas/BodyDisplay'
          type: array
          title: Bodies
      type: object
      required:
      - name
      - bodies
      title: DisplayModel
      description: 'A model reduced to what a player needs to draw it: names and shapes, no dynamics.'
    Durations:
      properties:
        takeoff:
          type: number
          maximum: 5.0
          exclusiveMinimum: 0.05
          title: Takeoff
          description: 'first stance: crouch and push (s)'
          default: 0.4
        flight:
          anyOf:
          - type: number
            maximum: 5.0
            exclusiveMinimum: 0.05
          - type: 'null'
          title: Flight
          description: each flight (s); default 0.25, over an obstacle 0.3 or more
        landing:
          type: number
          maximum: 5.0
          exclusiveMinimum: 0.05
          title: Landing
          description: each stance after a flight (s)
          default: 0.4
      additionalProperties: false
      type: object
      title: Durations
    EndEffector:
      properties:
        body:
          type: string
          maxLength: 64
          minLength: 1
          title: Body
          description: body of the model
        point:
          prefixItems:
          - type: number
            title: x
          - type: number
            title: y
          - type: number
            title: z
          type: array
          maxItems: 3
          minItems: 3
          title: Point
          description: in the body's frame (m)
          default:
          - 0.0
          - 0.0
          - 0.0
        target:
          $ref: '#/components/schemas/KeyframedPath'
          description: keyframed [x, y, z] (m)
      additionalProperties: false
      type: object
      required:
      - body
      - target
      title: EndEffector
    ErrorPublic:
      properties:
        detail:
          type: string
          title: Detail
      type: object
      required:
      - detail
      title: ErrorPublic
    Face:
      properties:
        nodes:
          items:
            type: string
            maxLength: 64
            minLength: 1
            pattern: ^[A-Za-z_][A-Za-z0-9_.-]*$
          type: array
          maxItems: 4
          minItems: 3
          title: Nodes
          description: 3 or 4 corners, counter-clockwise seen from outside
      additionalProperties: false
      type: object
      required:
      - nodes
      title: Face
    Fall:
      properties:
        coordinate:
          type: string
          title: Coordinate
        below:
          anyOf:
          - type: number
            maximum: 100.0
            minimum: -100.0
          - type: 'null'
          title: Below
          description: m or rad
        beyond:
          anyOf:
          - type: number
            maximum: 100.0
            exclusiveMinimum: 0.0
          - type: 'null'
          title: Beyond
          description: '|value| beyond this (m or rad)'
      additionalProperties: false
      type: object
      required:
      - coordinate
      title: Fall
      description: The creature has fallen once a coordinate goes below `below` or beyond +-`beyond`.
    FieldError:
      properties:
        loc:
          items:
            anyOf:
            - type: string
            - type: integer
          type: array
          title: Loc
        field:
          type: string
          title: Field
          description: dotted path of the field in the request body ('' for the body itself)
        msg:
          type: string
          title: Msg
          description: what is wrong, in words
        type:
          type: string
          title: Type
      type: object
      required:
      - loc
      - field
      - msg
      - type
      title: FieldError
    Figure:
      properties:
        type:
          type: string
          const: figure
          title: Type
        name:
          type: string
          maxLength: 32
          minLength: 1
          pattern: ^[A-Za-z_][A-Za-z0-9_]*$
          title: Name
        model:
          anyOf:
          - type: string
          - $ref: '#/components/schemas/Model'
          description: a built-in or stored (imported) model's name, or a whole model inline
        origin:
          prefixItems:
          - type: number
            title: x
          - type: number
            title: y
          - type: number
            title: z
          type: array
          maxItems: 3
          minItems: 3
          title: Origin
          description: where its root joints sit in the world (m); models with a floating base are placed
            by q0 instead
          default:
          - 0.0
          - 0.0
          - 0.0
        q0:
          additionalProperties:
            type: number
          type: object
          title: Q0
          description: initial coordinates by name (others zero)
          x-coordinates: q
        controller:
          type: string
          enum:
          - computed_torque
          - pd
          - cartesian
          - lqr
          - none
          title: Controller
          description: 'lqr: replays `reference` on any figure (floating base, underactuated, in contact):
            the iLQR nominal of the simulation and time-varying LQR gains about it'
          default: computed_torque
        gains:
          $ref: '#/components/schemas/Gains'
        gravity_compensation:
          type: boolean
          title: Gravity Compensation
          description: 'pd and cartesian: add g(q) to the servo'
          default: true
        joints:
          anyOf:
          - additionalProperties:
              $ref: '#/components/schemas/KeyframedPath'
            type: object
          - type: 'null'
          title: Joints
          description: reference per coordinate (one value per keyframe); others hold q0
          x-series:
            layout: keyframes
            min_samples: 1
            motion: coordinates
            qualified_by: name
        reference:
          anyOf:
          - $ref: '#/components/schemas/MotionReference'
          - $ref: '#/components/schemas/MotionCapture'
          - type: 'null'
          description: 'joint trajectories to track: samples, a job''s id, or a BVH clip {bvh, mapping,
            scale, interpolation}'
        end_effector:
          anyOf:
          - $ref: '#/components/schemas/EndEffector'
          - type: 'null'
          description: 'cartesian: the point and its target'
        lqr:
          $ref: '#/components/schemas/LqrWeights'
          description: 'lqr: the cost the gains minimize'
        mismatch:
          anyOf:
          - $ref: '#/components/schemas/Mismatch'
          - type: 'null'
          description: 'lqr: the simulated world differs from the designed one (masses, pushes); the open-loop
            replay too'
      additionalProperties: false
      type: object
      required:
      - type
      - name
      - model
      title: Figure
    FirstClip:
      properties:
        job:
          anyOf:
          - type: string
            maxLength: 64
          - type: 'null'
          title: Job
          description: id of a finished job whose Motion this is
        times:
          anyOf:
          - items:
              type: number
            type: array
            maxItems: 20000
            minItems: 4
          - type: 'null'
          title: Times
          description: s, increasing
        coordinates:
          anyOf:
          - additionalProperties:
              items:
                type: number
              type: array
            type: object
          - type: 'null'
          title: Coordinates
          description: coordinate -> value per time
        leave:
          type: number
          maximum: 10000.0
          minimum: 0.0
          title: Leave
          description: 's, in this clip''s time: where the transition starts'
      additionalProperties: false
      type: object
      required:
      - leave
      title: FirstClip
    FishBehaviourSpec:
      properties:
        kind:
          type: string
          const: fish_behaviour
          title: Kind
        behaviour:
          oneOf:
          - $ref: '#/components/schemas/physanim__control__fish__behaviour__Seek'
          - $ref: '#/components/schemas/FollowPath'
          - $ref: '#/components/schemas/Script'
          title: Behaviour
          discriminator:
            propertyName: mode
            mapping:
              path: '#/components/schemas/FollowPath'
              script: '#/components/schemas/Script'
              seek: '#/components/schemas/physanim__control__fish__behaviour__Seek'
        skills:
          anyOf:
          - $ref: '#/components/schemas/FishSkills'
          - type: 'null'
          description: 'a learned skill table (a fish job''s solver_state.skills); default: the one shipped
            for the fish'
        skills_job:
          anyOf:
          - type: string
            maxLength: 64
          - type: 'null'
          title: Skills Job
          description: id of a `fish` job with `skills` whose table to use (copied into `skills` at submission)
        duration:
          type: number
          maximum: 600.0
          exclusiveMinimum: 0.0
          title: Duration
          description: longest simulated time (s)
          default: 60.0
        interval:
          type: number
          maximum: 2.0
          minimum: 0.02
          title: Interval
          description: how often the fish looks and decides (s)
          default: 0.1
        output_every:
          anyOf:
          - type: integer
            maximum: 1000000.0
            minimum: 1.0
          - type: 'null'
          title: Output Every
          description: 'keep every k-th step in the Motion (and the last); default: 100 samples a second'
      additionalProperties: false
      type: object
      required:
      - kind
      - behaviour
      title: FishBehaviourSpec
      description: The fish's skills sequenced by a script, or steered to a target or along a path by
        what it senses.
      examples:
      - behaviour:
          mode: seek
          obstacles:
          - centre:
            - 5.0
            - 0.0
            - 0.0
            radius: 0.8
          target:
          - 10.4
          - 0.0
          - 0.0
        kind: fish_behaviour
    FishSkills:
      properties:
        trial:
          $ref: '#/components/schemas/FishTrial'
        gaits:
          items:
            $ref: '#/components/schemas/GaitEntry'
          type: array
          minItems: 1
          title: Gaits
      additionalProperties: false
      type: object
      required:
      - trial
      - gaits
      title: FishSkills
      description: Gaits by speed (ascending) with their turns, learned for one body in one water.
    FishSpec:
      properties:
        kind:
          type: string
          const: fish
          title: Kind
        body:
          anyOf:
          - type: string
          - $ref: '#/components/schemas/MassSpringBody'
          description: a built-in mass-spring body (fish, eel) or one given inline
          default: fish
        water_resistance:
          type: number
          maximum: 100000.0
          minimum: 0.0
          title: Water Resistance
          description: 'rho of the water''s face force (kg/m^3); 0: no water'
          default: 300.0
        dt:
          type: number
          maximum: 0.002
          exclusiveMinimum: 0.0
          title: Dt
          description: time step (s)
          default: 0.001
        integrator:
          type: string
          enum:
          - euler
          - rk4
          title: Integrator
          description: semi-implicit Euler (the paper's) or RK4
          default: euler
        controller:
          anyOf:
          - $ref: '#/components/schemas/SwimController'
          - type: 'null'
          description: 'a gait to swim (a learned one: a fish job''s solver_state.controller); without
            it, one is learned'
        learn:
          anyOf:
          - $ref: '#/components/schemas/LearnSettings'
          - type: 'null'
          description: how to learn (default settings if neither this nor `controller` is given)
        speed:
          anyOf:
          - type: number
            maximum: 10.0
            exclusiveMinimum: 0.0
          - type: 'null'
          title: Speed
          description: 'learn the gait of this speed (m/s); default: the fastest'
        skills:
          anyOf:
          - $ref: '#/components/schemas/SkillSettings'
          - type: 'null'
          description: learn swim(speed) and turn(speed, angle) over a grid of speeds (with `learn` settings
            for each gait)
        duration:
          type: number
          maximum: 120.0
          exclusiveMinimum: 2.0
          title: Duration
          description: seconds of the swim shown
          default: 10.0
        output_every:
          anyOf:
          - type: integer
            maximum: 1000000.0
            minimum: 1.0
          - type: 'null'
          title: Output Every
          description: 'keep every k-th step in the Motion (and the last); default: at most 2001 samples'
      additionalProperties: false
      type: object
      required:
      - kind
      title: FishSpec
      description: Learn a swimming gait for a mass-spring fish, or swim a given one.
      examples:
      - body: fish
        kind: fish
        learn:
          generations: 15
          seed: 1
    FishTrial:
      properties:
        body:
          anyOf:
          - type: string
          - $ref: '#/components/schemas/MassSpringBody'
          description: a built-in mass-spring body (fish, eel) or one given inline
          default: fish
        water_resistance:
          type: number
          maximum: 100000.0
          minimum: 0.0
          title: Water Resistance
          description: 'rho of the water''s face force (kg/m^3); 0: no water'
          default: 300.0
        dt:
          type: number
          maximum: 0.002
          exclusiveMinimum: 0.0
          title: Dt
          description: time step (s)
          default: 0.001
        integrator:
          type: string
          enum:
          - euler
          - rk4
          title: Integrator
          description: semi-implicit Euler (the paper's) or RK4
          default: euler
      additionalProperties: false
      type: object
      title: FishTrial
      description: Which body, in which water, stepped how.
    FloorSeek:
      properties:
        target:
          type: number
          maximum: 100.0
          minimum: -100.0
          title: Target
          description: x of the point on the floor to go to (m); the biped walks forward only, so its
            target is ahead of its start (x = 0)
        velocity:
          type: number
          maximum: 5.0
          exclusiveMinimum: 0.0
          title: Velocity
          description: cruising speed (m/s)
          default: 0.75
        arrive_radius:
          type: number
          maximum: 10.0
          exclusiveMinimum: 0.0
          title: Arrive Radius
          description: arrived within this distance (m); hopping in place the hopper rocks by about 0.1
            m, so less than 0.15 is hard to hold
          default: 0.3
        hold:
          type: number
          maximum: 60.0
          minimum: 0.0
          title: Hold
          description: stay at the target this long (s)
          default: 3.0
      additionalProperties: false
      type: object
      required:
      - target
      title: FloorSeek
      description: Go to a point on the floor and stop there (the hopper hops in place, the biped steps
        in place).
    Fluid:
      properties:
        tangential_drag:
          type: number
          maximum: 1000.0
          minimum: 0.0
          title: Tangential Drag
          description: along a link, per metre (N s/m^2)
          default: 0.5
        normal_drag:
          type: number
          maximum: 1000.0
          minimum: 0.0
          title: Normal Drag
          description: across a link, per metre (N s/m^2)
          default: 5.0
      additionalProperties: false
      type: object
      title: Fluid
    FollowPath:
      properties:
        mode:
          type: string
          const: path
          title: Mode
          default: path
        waypoints:
          items:
            prefixItems:
            - type: number
              title: x
            - type: number
              title: y
            - type: number
              title: z
            type: array
            maxItems: 3
            minItems: 3
          type: array
          maxItems: 256
          minItems: 1
          title: Waypoints
          description: visited in order (m)
        speed:
          anyOf:
          - type: number
            maximum: 10.0
            exclusiveMinimum: 0.0
          - type: 'null'
          title: Speed
          description: 'm/s; default: the fastest learned'
        reach:
          type: number
          maximum: 100.0
          exclusiveMinimum: 0.0
          title: Reach
          description: a waypoint counts within this distance (m)
          default: 0.4
        obstacles:
          items:
            $ref: '#/components/schemas/physanim__control__fish__behaviour__Obstacle'
          type: array
          maxItems: 64
          title: Obstacles
      additionalProperties: false
      type: object
      required:
      - waypoints
      title: FollowPath
    FootPlacement:
      properties:
        type:
          type: string
          const: foot_placement
          title: Type
        joint:
          type: string
          title: Joint
        foot:
          type: string
          title: Foot
        speed:
          anyOf:
          - type: number
          - type: string
          title: Speed
          description: commanded forward speed (m/s)
          default: 0.0
        stance_time:
          anyOf:
          - type: number
          - type: string
          title: Stance Time
          description: T_s, the expected stance duration (s)
          default: 0.2
        gain:
          anyOf:
          - type: number
          - type: string
          title: Gain
          description: k (s)
          default: 0.05
        kp:
          anyOf:
          - type: number
          - type: string
          title: Kp
          description: N m/rad
          default: 100.0
        kd:
          anyOf:
          - type: number
          - type: string
          title: Kd
          description: N m s/rad
          default: 5.0
      additionalProperties: false
      type: object
      required:
      - type
      - joint
      - foot
      title: FootPlacement
      description: 'Raibert''s foot placement: put the foot x_f = v T_s / 2 + k (v - speed) ahead of the
        hip (v = com_vx),

        servoing the leg''s world angle (from the hip to the foot) through `joint`.'
    FootPlacement3D:
      properties:
        type:
          type: string
          const: foot_placement_3d
          title: Type
        joint:
          type: string
          title: Joint
        foot:
          type: string
          title: Foot
        speed:
          anyOf:
          - type: number
          - type: string
          title: Speed
          description: commanded forward speed (m/s)
          default: 0.0
        lateral_speed:
          anyOf:
          - type: number
          - type: string
          title: Lateral Speed
          description: commanded speed to the right (m/s)
          default: 0.0
        width:
          anyOf:
          - type: number
          - type: string
          title: Width
          description: the foot's offset to the right of the hip at rest (m)
          default: 0.0
        stance_time:
          anyOf:
          - type: number
          - type: string
          title: Stance Time
          description: T_s, the expected stance duration (s)
          default: 0.2
        gain:
          anyOf:
          - type: number
          - type: string
          title: Gain
          description: k (s)
          default: 0.05
        kp:
          anyOf:
          - type: number
          - type: string
          title: Kp
          description: N m/rad
          default: 100.0
        kd:
          anyOf:
          - type: number
          - type: string
          title: Kd
          description: N m s/rad
          default: 5.0
      additionalProperties: false
      type: object
      required:
      - type
      - joint
      - foot
      title: FootPlacement3D
      description: 'Raibert''s foot placement in both directions through a ball hip (3D models): put the
        foot x_f = v_x T_s / 2

        + k (v_x - speed) ahead of the hip and z_f = width + v_z T_s / 2 + k (v_z - lateral_speed) to
        its right, v the

        centre of mass''s velocity in the heading frame, by servoing the leg''s angles (hip to foot, in
        the heading frame)

        to asin(x_f / L) forward and asin(z_f / L) sideways, and the thigh''s yaw to the heading.'
    Formation:
      properties:
        type:
          type: string
          const: formation
          title: Type
        leader:
          type: string
          maxLength: 32
          minLength: 1
          pattern: ^[A-Za-z_][A-Za-z0-9_]*$
          title: Leader
        offsets:
          additionalProperties:
            prefixItems:
            - type: number
              title: x
            - type: number
              title: y
            - type: number
              title: z
            type: array
            maxItems: 3
            minItems: 3
          type: object
          title: Offsets
          description: member -> offset from the leader's target (m)
      additionalProperties: false
      type: object
      required:
      - type
      - leader
      - offsets
      title: Formation
    ForwardEntry:
      properties:
        velocity:
          type: number
          title: Velocity
          description: m/s
        controller:
          $ref: '#/components/schemas/OscillatorSpec'
      additionalProperties: false
      type: object
      required:
      - velocity
      - controller
      title: ForwardEntry
    Gains:
      properties:
        kp:
          type: number
          maximum: 1000000.0
          minimum: 0.0
          title: Kp
          description: stiffness (N/m for points; 1/s^2 for computed torque; N m/rad for a joint servo)
          default: 50.0
        kd:
          type: number
          maximum: 1000000.0
          minimum: 0.0
          title: Kd
          description: damping (N s/m; 1/s; N m s/rad)
          default: 10.0
      additionalProperties: false
      type: object
      title: Gains
    GaitEntry:
      properties:
        speed:
          type: number
          title: Speed
          description: measured speed of this gait along its heading (m/s)
        controller:
          $ref: '#/components/schemas/SwimController'
        turn_bias:
          additionalProperties:
            type: number
          type: object
          title: Turn Bias
          description: 'per segment: the bias that turns this gait left (negated: right)'
        left_rate:
          type: number
          exclusiveMinimum: 0.0
          title: Left Rate
          description: measured yaw rate of the left turn (rad/s)
        right_rate:
          type: number
          exclusiveMaximum: 0.0
          title: Right Rate
          description: measured yaw rate of the right turn (rad/s, negative)
      additionalProperties: false
      type: object
      required:
      - speed
      - controller
      - turn_bias
      - left_rate
      - right_rate
      title: GaitEntry
    Geometry:
      properties:
        type:
          type: string
          enum:
          - sphere
          - box
          - capsule
          - cylinder
          title: Type
        size:
          items:
            type: number
          type: array
          maxItems: 3
          minItems: 1
          title: Size
          description: sphere [r]; box [x, y, z]; capsule/cylinder [r, length] (m)
        position:
          prefixItems:
          - type: number
            title: x
          - type: number
            title: y
          - type: number
            title: z
          type: array
          maxItems: 3
          minItems: 3
          title: Position
          description: offset in the body frame (m)
          default:
          - 0.0
          - 0.0
          - 0.0
        quaternion:
          prefixItems:
          - type: number
            title: w
          - type: number
            title: x
          - type: number
            title: y
          - type: number
            title: z
          type: array
          maxItems: 4
          minItems: 4
          title: Quaternion
          description: rotation in the body frame [w, x, y, z]
          default:
          - 1.0
          - 0.0
          - 0.0
          - 0.0
        color:
          type: string
          pattern: ^#[0-9a-fA-F]{6}$
          title: Color
          default: '#8aa4c8'
      additionalProperties: false
      type: object
      required:
      - type
      - size
      title: Geometry
      description: One visual shape attached to a body, posed in the body's frame.
    Ghost:
      properties:
        name:
          type: string
          title: Name
        label:
          type: string
          title: Label
          default: ''
        coordinates:
          additionalProperties:
            items:
              type: number
            type: array
          type: object
          title: Coordinates
          description: one value per sample of the Motion
        forces:
          additionalProperties:
            items:
              type: number
            type: array
          type: object
          title: Forces
          description: what this motion needs, per sample
        bodies:
          additionalProperties:
            $ref: '#/components/schemas/BodyTrack'
          type: object
          title: Bodies
      type: object
      required:
      - name
      - coordinates
      - bodies
      title: Ghost
      description: 'Another motion over the same sample times, drawn faint beside the result (a baseline
        it is

        compared with).'
    Graph:
      properties:
        parameters:
          additionalProperties:
            type: number
          type: object
          title: Parameters
          description: named numbers the expressions use; with every number of a law, what `tune` can
            optimize
        memory:
          additionalProperties:
            type: number
          type: object
          maxProperties: 16
          title: Memory
          description: named values the transitions set (their `set`) and expressions read, with initial
            values; e.g. the last stance duration
        initial:
          anyOf:
          - type: string
          - type: 'null'
          title: Initial
          description: the state at t = 0; default the first
        states:
          items:
            $ref: '#/components/schemas/State'
          type: array
          maxItems: 64
          minItems: 1
          title: States
      additionalProperties: false
      type: object
      required:
      - states
      title: Graph
      description: States, one active at a time, each with its laws; the active state switches on its
        transitions.
    GraphEdge:
      properties:
        source:
          type: string
          title: Source
        target:
          type: string
          title: Target
        condition:
          type: string
          title: Condition
      type: object
      required:
      - source
      - target
      - condition
      title: GraphEdge
      description: 'A transition of a control graph: from a state to another when its condition holds.'
    GraphPreset:
      properties:
        name:
          type: string
          title: Name
        model:
          type: string
          title: Model
          description: the built-in model the graph is written for
        graph:
          additionalProperties: true
          type: object
          title: Graph
          description: 'the graph inline: parameters, memory, initial, states (the shape a spec''s `graph`
            takes, see docs/control_graph.md)'
        q0:
          anyOf:
          - additionalProperties:
              type: number
            type: object
          - type: 'null'
          title: Q0
          description: the initial coordinates the graph is written for (a spec naming the preset gets
            them when it gives none)
        v0:
          anyOf:
          - additionalProperties:
              type: number
            type: object
          - type: 'null'
          title: V0
          description: the initial velocities it is written for
      type: object
      required:
      - name
      - model
      - graph
      title: GraphPreset
    GraphSummary:
      properties:
        name:
          type: string
          title: Name
          description: what a spec's `graph` may say, e.g. 'raibert_hopper'
        model:
          type: string
          title: Model
          description: the built-in model the graph is written for (GET /api/models/{name})
        states:
          type: integer
          title: States
          description: number of states
      type: object
      required:
      - name
      - model
      - states
      title: GraphSummary
    GraphSwitch:
      properties:
        time:
          type: number
          title: Time
          description: s
        source:
          type: string
          title: Source
        target:
          type: string
          title: Target
      type: object
      required:
      - time
      - source
      - target
      title: GraphSwitch
      description: A transition taken during the motion.
    GraphTrace:
      properties:
        states:
          items:
            type: string
          type: array
          title: States
        edges:
          items:
            $ref: '#/components/schemas/GraphEdge'
          type: array
          title: Edges
        state_index:
          items:
            type: integer
          type: array
          title: State Index
          description: the active state, an index into `states`, per sample
        switches:
          items:
            $ref: '#/components/schemas/GraphSwitch'
          type: array
          title: Switches
          description: every transition taken, in time order
      type: object
      required:
      - states
      - edges
      - state_index
      - switches
      title: GraphTrace
      description: A control graph and the path the motion took through it (for drawing and highlighting).
    GroundClearance:
      properties:
        name:
          anyOf:
          - type: string
            maxLength: 80
          - type: 'null'
          title: Name
          description: name of the constraint in reports
        type:
          type: string
          const: ground_clearance
          title: Type
        points:
          anyOf:
          - items:
              type: string
            type: array
          - type: 'null'
          title: Points
          description: 'contact point names; default: all of the model''s'
        bodies:
          items:
            $ref: '#/components/schemas/BodyPoint'
          type: array
          maxItems: 64
          title: Bodies
          description: more points, fixed in bodies, kept above the ground at every node
        min_height:
          type: number
          maximum: 100.0
          minimum: -0.05
          title: Min Height
          description: clearance (m); a few millimetres below zero for a motion that continues clips on
            a soft ground (their feet sink)
          default: 0.0
      additionalProperties: false
      type: object
      required:
      - type
      title: GroundClearance
      description: 'No ground penetration: these points at least `min_height` above y = 0 wherever they
        are not in contact.'
    GroundContact:
      properties:
        stiffness:
          type: number
          maximum: 100000000.0
          exclusiveMinimum: 0.0
          title: Stiffness
          description: normal stiffness per contact point (N/m)
          default: 20000.0
        damping:
          type: number
          maximum: 1000000.0
          minimum: 0.0
          title: Damping
          description: normal damping per contact point (N s/m)
          default: 300.0
        friction:
          type: number
          maximum: 5.0
          minimum: 0.0
          title: Friction
          description: Coulomb friction coefficient (dimensionless)
          default: 0.8
        slip_velocity:
          type: number
          maximum: 1.0
          exclusiveMinimum: 0.0
          title: Slip Velocity
          description: 'slip speed that smooths Coulomb friction: |f_t| = mu f_n / sqrt(2) there (m/s)'
          default: 0.01
      additionalProperties: false
      type: object
      title: GroundContact
      description: 'The ground plane y = 0 used in simulation: a spring-damper pushing up, smoothed Coulomb
        friction.'
    GuessSpec:
      properties:
        times:
          items:
            type: number
          type: array
          maxItems: 10000
          minItems: 2
          title: Times
          description: s, strictly increasing
        q:
          additionalProperties:
            items:
              type: number
            type: array
          type: object
          title: Q
          description: coordinate name -> value at each time (rad or m)
      additionalProperties: false
      type: object
      required:
      - times
      - q
      title: GuessSpec
      description: 'An initial guess: coordinates at increasing times (others start at 0).'
    HTTPValidationError:
      properties:
        detail:
          items:
            $ref: '#/components/schemas/ValidationError'
          type: array
          title: Detail
      type: object
      title: HTTPValidationError
    Handle:
      properties:
        name:
          type: string
          title: Name
        label:
          type: string
          title: Label
          default: ''
        position:
          items:
            type: number
          type: array
          title: Position
          description: '[x, y, z] in metres, world frame'
        bind:
          additionalProperties:
            type: string
          propertyNames:
            enum:
            - x
            - y
            - z
          type: object
          title: Bind
          description: 'world axis -> JSON path of the spec field it sets, e.g. {''x'': ''end''} or {''x'':
            ''target.x''}'
      type: object
      required:
      - name
      - position
      - bind
      title: Handle
      description: 'A point in the scene bound to spec fields: dragging it edits the spec.'
    HealthPublic:
      properties:
        status:
          type: string
          enum:
          - ok
          - degraded
          title: Status
          description: 'degraded: something the jobs need is down (`problems` says what); the answer is
            then a 503'
        version:
          type: string
          title: Version
        engine:
          type: string
          title: Engine
        running_jobs:
          anyOf:
          - type: integer
          - type: 'null'
          title: Running Jobs
          description: jobs running now (None when the store does not answer)
        queued_jobs:
          anyOf:
          - type: integer
          - type: 'null'
          title: Queued Jobs
          description: jobs waiting for a worker
        oldest_queued_s:
          anyOf:
          - type: number
          - type: 'null'
          title: Oldest Queued S
          description: how long the oldest queued job has waited (s)
        workers:
          anyOf:
          - type: integer
          - type: 'null'
          title: Workers
          description: 'rq: live workers on the queue; embedded: job slots'
        problems:
          items:
            type: string
          type: array
          title: Problems
          description: what is down, in words
      type: object
      required:
      - status
      - version
      - engine
      - running_jobs
      title: HealthPublic
    HybridSpec:
      properties:
        kind:
          type: string
          const: hybrid
          title: Kind
        model:
          anyOf:
          - type: string
          - $ref: '#/components/schemas/Model'
          description: a built-in model's name (GET /api/models) or a whole model inline
          default: double_pendulum
        times:
          items:
            type: number
          type: array
          minItems: 2
          title: Times
          description: sample times (s) of the given motions and forces, strictly increasing; the motion
            runs from the first to the last
        motion:
          additionalProperties:
            items:
              type: number
            type: array
          type: object
          title: Motion
          description: 'motion-given DOFs: name -> position per sample time (m or rad), followed along
            a cubic spline'
          x-series:
            layout: columns
            min_samples: 2
            motion: coordinates
            times: times
        force:
          additionalProperties:
            items:
              type: number
            type: array
          type: object
          title: Force
          description: 'force-given DOFs: name -> generalized force per sample time (N or N m), piecewise
            linear; DOFs named in neither are force-given with zero force'
          x-series:
            layout: columns
            min_samples: 2
            motion: forces
            times: times
        q0:
          anyOf:
          - additionalProperties:
              type: number
            type: object
          - items:
              type: number
            type: array
          - type: 'null'
          title: Q0
          description: initial coordinates of the force-given DOFs (as simulate's q0); motion-given DOFs
            start on their trajectory
          x-coordinates: q
        v0:
          anyOf:
          - additionalProperties:
              type: number
            type: object
          - items:
              type: number
            type: array
          - type: 'null'
          title: V0
          description: initial velocities of the force-given DOFs (m/s, rad/s)
          x-coordinates: v
        dt:
          type: number
          maximum: 0.1
          exclusiveMinimum: 0.0
          title: Dt
          description: time step (s)
          default: 0.001
        integrator:
          type: string
          enum:
          - rk4
          - euler
          title: Integrator
          description: classical RK4 or semi-implicit Euler
          default: rk4
        contact:
          type: boolean
          title: Contact
          description: the ground plane y = 0 pushes on the model's contact points
          default: true
        ground:
          anyOf:
          - $ref: '#/components/schemas/GroundContact'
          - type: 'null'
          description: ground parameters; default the model's own
        output_every:
          anyOf:
          - type: integer
            maximum: 1000000.0
            minimum: 1.0
          - type: 'null'
          title: Output Every
          description: 'keep every k-th step in the Motion (and the last); default: at most 2001 samples'
      additionalProperties: false
      type: object
      required:
      - kind
      - times
      title: HybridSpec
      description: Per DOF, its force or its motion over time; the other is deduced.
      examples:
      - kind: hybrid
        model: double_pendulum
        motion:
          shoulder:
          - 0.0
          - 0.5
          - 0.0
          - -0.5
          - 0.0
        times:
        - 0.0
        - 0.5
        - 1.0
        - 1.5
        - 2.0
    InverseSpec:
      properties:
        kind:
          type: string
          const: inverse
          title: Kind
        model:
          anyOf:
          - type: string
          - $ref: '#/components/schemas/Model'
          description: a built-in model's name (GET /api/models) or a whole model inline
          default: double_pendulum
        trajectory:
          anyOf:
          - $ref: '#/components/schemas/Samples'
          - $ref: '#/components/schemas/MotionCapture'
          description: 'the motion: sample times (s) and, per coordinate name, its values (m, rad; quaternion
            components); coordinates not named stay neutral. Or a BVH clip, {"bvh": text, "mapping": {BVH
            joint: model joint}}, whose frames become the samples (the job keeps those)'
          x-series:
            layout: samples
            min_samples: 3
            motion: coordinates
        differentiation:
          type: string
          enum:
          - finite_difference
          - spline
          title: Differentiation
          description: 'how velocities and accelerations come from the samples: second-order finite differences,
            or the not-a-knot cubic spline through them'
          default: finite_difference
        velocities:
          anyOf:
          - additionalProperties:
              items:
                type: number
              type: array
            type: object
          - type: 'null'
          title: Velocities
          description: given velocities per velocity name, one per sample (m/s, rad/s); others differentiated
        accelerations:
          anyOf:
          - additionalProperties:
              items:
                type: number
              type: array
            type: object
          - type: 'null'
          title: Accelerations
          description: given accelerations per velocity name, one per sample (m/s^2, rad/s^2)
        contact:
          type: boolean
          title: Contact
          description: split a floating base's forces among contact points in stance
          default: true
        friction:
          anyOf:
          - type: number
            maximum: 5.0
            minimum: 0.0
          - type: 'null'
          title: Friction
          description: Coulomb friction coefficient of the contacts; default the model's ground friction
        stance_height:
          type: number
          maximum: 1.0
          minimum: 0.0
          title: Stance Height
          description: a contact point at most this high (m) is in stance, unless `stance` gives the schedule
          default: 0.005
        stance:
          anyOf:
          - additionalProperties:
              items:
                prefixItems:
                - type: number
                  title: start
                - type: number
                  title: end
                type: array
                maxItems: 2
                minItems: 2
              type: array
            type: object
          - type: 'null'
          title: Stance
          description: 'contact schedule: per contact point, its stance intervals [start, end] (s); points
            not named are never in stance'
      additionalProperties: false
      type: object
      required:
      - kind
      - trajectory
      title: InverseSpec
      description: The generalized forces (and, for a floating base, the contact forces) that produce
        a given motion.
      examples:
      - kind: inverse
        model: pendulum
        trajectory:
          times:
          - 0.0
          - 0.5
          - 1.0
          - 1.5
          - 2.0
          values:
            hinge:
            - 0.0
            - 0.4
            - 0.8
            - 0.4
            - 0.0
    JobError:
      properties:
        code:
          type: string
          title: Code
          description: e.g. infeasible, iteration_limit, exception, process_died, interrupted, cancelled
        message:
          type: string
          title: Message
        details:
          anyOf:
          - additionalProperties: true
            type: object
          - type: 'null'
          title: Details
      type: object
      required:
      - code
      - message
      title: JobError
    JobPublic:
      properties:
        id:
          type: string
          title: Id
        kind:
          type: string
          title: Kind
        status:
          type: string
          enum:
          - queued
          - running
          - succeeded
          - infeasible
          - failed
          - cancelled
          title: Status
        created_at:
          type: string
          format: date-time
          title: Created At
        started_at:
          anyOf:
          - type: string
            format: date-time
          - type: 'null'
          title: Started At
        finished_at:
          anyOf:
          - type: string
            format: date-time
          - type: 'null'
          title: Finished At
        progress:
          anyOf:
          - $ref: '#/components/schemas/ProgressPublic'
          - type: 'null'
        error:
          anyOf:
          - $ref: '#/components/schemas/JobError'
          - type: 'null'
        spec:
          additionalProperties: true
          type: object
          title: Spec
        worker:
          anyOf:
          - type: string
          - type: 'null'
          title: Worker
          description: who runs or ran it, e.g. embedded:HOST:PID or rq:NAME
        pid:
          anyOf:
          - type: integer
          - type: 'null'
          title: Pid
          description: the process that runs or ran it
        priority:
          type: string
          enum:
          - interactive
          - batch
          title: Priority
          description: 'interactive: a short job a person waits for, started before batch jobs (and in
            slots of its own) and stopped past PHYSANIM_INTERACTIVE_TIMEOUT_S; batch: everything else'
          default: batch
      type: object
      required:
      - id
      - kind
      - status
      - created_at
      - spec
      title: JobPublic
    JobsPublic:
      properties:
        data:
          items:
            $ref: '#/components/schemas/JobPublic'
          type: array
          title: Data
        count:
          type: integer
          title: Count
          description: number of jobs in the store
      type: object
      required:
      - data
      - count
      title: JobsPublic
    Joint:
      properties:
        name:
          anyOf:
          - type: string
            maxLength: 64
            minLength: 1
            pattern: ^[A-Za-z_][A-Za-z0-9_.-]*$
          - type: 'null'
          title: Name
          description: unique joint name; defaults to the body's name
        type:
          type: string
          enum:
          - revolute
          - prismatic
          - fixed
          - planar
          - ball
          - free
          title: Type
        position:
          prefixItems:
          - type: number
            maximum: 100.0
            minimum: -100.0
            title: x
          - type: number
            maximum: 100.0
            minimum: -100.0
            title: y
          - type: number
            maximum: 100.0
            minimum: -100.0
            title: z
          type: array
          maxItems: 3
          minItems: 3
          title: Position
          description: joint origin in the parent body's frame (m)
          default:
          - 0.0
          - 0.0
          - 0.0
        quaternion:
          prefixItems:
          - type: number
            maximum: 1.0
            minimum: -1.0
            title: w
          - type: number
            maximum: 1.0
            minimum: -1.0
            title: x
          - type: number
            maximum: 1.0
            minimum: -1.0
            title: y
          - type: number
            maximum: 1.0
            minimum: -1.0
            title: z
          type: array
          maxItems: 4
          minItems: 4
          title: Quaternion
          description: orientation of the joint frame in the parent frame [w, x, y, z]; normalized
          default:
          - 1.0
          - 0.0
          - 0.0
          - 0.0
        axis:
          prefixItems:
          - type: number
            maximum: 1.0
            minimum: -1.0
            title: x
          - type: number
            maximum: 1.0
            minimum: -1.0
            title: y
          - type: number
            maximum: 1.0
            minimum: -1.0
            title: z
          type: array
          maxItems: 3
          minItems: 3
          title: Axis
          description: 'revolute: rotation axis, prismatic: sliding direction, in the joint frame; normalized'
          default:
          - 0.0
          - 0.0
          - 1.0
        lower:
          anyOf:
          - type: number
            maximum: 1000.0
            minimum: -1000.0
          - type: 'null'
          title: Lower
          description: lower limit (rad or m), 1-DOF joints
        upper:
          anyOf:
          - type: number
            maximum: 1000.0
            minimum: -1000.0
          - type: 'null'
          title: Upper
          description: upper limit (rad or m), 1-DOF joints
        damping:
          type: number
          maximum: 100000.0
          minimum: 0.0
          title: Damping
          description: viscous damping at each DOF (N m s/rad or N s/m)
          default: 0.0
        stiffness:
          type: number
          maximum: 10000000.0
          minimum: 0.0
          title: Stiffness
          description: spring stiffness, 1-DOF joints (N m/rad or N/m)
          default: 0.0
        rest:
          type: number
          maximum: 1000.0
          minimum: -1000.0
          title: Rest
          description: spring rest position (rad or m)
          default: 0.0
      additionalProperties: false
      type: object
      required:
      - type
      title: Joint
      description: How a body moves relative to its parent.
    JointLimits:
      properties:
        name:
          anyOf:
          - type: string
            maxLength: 80
          - type: 'null'
          title: Name
          description: name of the constraint in reports
        type:
          type: string
          const: joint_limits
          title: Type
        limits:
          anyOf:
          - additionalProperties:
              prefixItems:
              - type: number
                maximum: 10000.0
                minimum: -10000.0
                title: lower
              - type: number
                maximum: 10000.0
                minimum: -10000.0
                title: upper
              type: array
              maxItems: 2
              minItems: 2
            type: object
          - type: 'null'
          title: Limits
          description: 'coordinate -> [lower, upper] (rad or m); default: the model''s joint limits'
      additionalProperties: false
      type: object
      required:
      - type
      title: JointLimits
      description: 'Coordinates within limits at every sample (bounds on the variables): the model''s,
        or these.'
    JumpSpec:
      properties:
        kind:
          type: string
          const: jump
          title: Kind
        model:
          type: string
          const: luxo
          title: Model
          description: the lamp
          default: luxo
        target:
          $ref: '#/components/schemas/Target'
        obstacle:
          anyOf:
          - $ref: '#/components/schemas/ObstacleSpec'
          - type: 'null'
        hops:
          type: integer
          maximum: 4.0
          minimum: 1.0
          title: Hops
          description: jumps in a row; only the last landing is at the target
          default: 1
        durations:
          $ref: '#/components/schemas/Durations'
        free_durations:
          type: boolean
          title: Free Durations
          description: durations free in [1/2, 2] x the given ones
          default: false
        time_weight:
          type: number
          maximum: 10000.0
          minimum: 0.0
          title: Time Weight
          description: cost per second of motion when free
          default: 1.0
        base_mass_scale:
          type: number
          maximum: 4.0
          minimum: 0.25
          title: Base Mass Scale
          description: factor on the base's mass and inertia
          default: 1.0
          x-scene:
            max: 4.0
            min: 0.25
            widget: slider
        torque_scale:
          type: number
          maximum: 10.0
          exclusiveMinimum: 0.0
          title: Torque Scale
          description: factor on the model's torque limits
          default: 1.0
          x-scene:
            max: 3.0
            min: 0.25
            widget: slider
        friction:
          anyOf:
          - type: number
            maximum: 5.0
            minimum: 0.0
          - type: 'null'
          title: Friction
          description: 'friction coefficient the plan may use (default: the ground''s, 0.9); below it,
            a margin for a replay in simulation'
        contact_margin:
          type: number
          maximum: 50.0
          minimum: 0.0
          title: Contact Margin
          description: 'N each of heel and toe push at least in every stance, inside the friction cone
            by as much: a margin for a replay'
          default: 0.0
        transcription:
          type: string
          enum:
          - finite_differences
          - hermite_simpson
          - bspline
          title: Transcription
          default: hermite_simpson
        steps:
          type: integer
          maximum: 600.0
          minimum: 12.0
          title: Steps
          description: time steps (intervals) in all, shared by duration
          default: 40
        max_iterations:
          type: integer
          maximum: 5000.0
          minimum: 1.0
          title: Max Iterations
          description: IPOPT iteration limit
          default: 500
        warm_start:
          anyOf:
          - type: string
            maxLength: 64
          - type: 'null'
          title: Warm Start
          description: id of an earlier jump job to start from
      additionalProperties: false
      type: object
      required:
      - kind
      title: JumpSpec
      description: A Luxo jump to `target.x`.
    Keyframe:
      properties:
        time:
          type: number
          maximum: 10000.0
          minimum: 0.0
          title: Time
          description: s
        value:
          items:
            type: number
          type: array
          maxItems: 64
          minItems: 1
          title: Value
          description: where the target is at that time (m for points, rad or m for joints)
      additionalProperties: false
      type: object
      required:
      - time
      - value
      title: Keyframe
    KeyframedPath:
      properties:
        keyframes:
          items:
            $ref: '#/components/schemas/Keyframe'
          type: array
          maxItems: 1000
          minItems: 1
          title: Keyframes
          description: in increasing time
        interpolation:
          type: string
          enum:
          - linear
          - cubic
          title: Interpolation
          description: '''linear'' or ''cubic'' (C2 spline, at rest at both ends)'
          default: cubic
      additionalProperties: false
      type: object
      required:
      - keyframes
      title: KeyframedPath
      description: A target moving through keyframes.
    LearnSettings:
      properties:
        keyframes:
          type: integer
          maximum: 24.0
          minimum: 2.0
          title: Keyframes
          description: activations per segment and period
          default: 6
        generations:
          type: integer
          maximum: 500.0
          minimum: 1.0
          title: Generations
          description: CMA-ES generations per learned gait
          default: 30
        population:
          anyOf:
          - type: integer
            maximum: 128.0
            minimum: 4.0
          - type: 'null'
          title: Population
          description: trials per generation; default 4 + 3 ln(n)
        sigma:
          type: number
          maximum: 1.0
          exclusiveMinimum: 0.0
          title: Sigma
          description: CMA-ES's first step, a fraction of each range
          default: 0.3
        trial_s:
          type: number
          maximum: 60.0
          minimum: 1.0
          title: Trial S
          description: simulated seconds per trial
          default: 6.0
        settle_s:
          type: number
          maximum: 30.0
          minimum: 0.0
          title: Settle S
          description: start-up a trial's score skips (s)
          default: 2.0
        effort:
          type: number
          maximum: 10.0
          minimum: 0.0
          title: Effort
          description: weight of the mean activation
          default: 0.05
        seed:
          type: integer
          maximum: 2147483647.0
          minimum: 1.0
          title: Seed
          default: 1
      additionalProperties: false
      type: object
      title: LearnSettings
    LocomotionSpec:
      properties:
        kind:
          type: string
          const: locomotion
          title: Kind
        creature:
          type: string
          enum:
          - swimmer
          - hopper
          - biped
          title: Creature
          description: 'the swimmer (in water), Raibert''s planar hopper or the planar biped (each under
            its control graph: raibert_hopper, simbicon_walk)'
          default: swimmer
        skills:
          anyOf:
          - $ref: '#/components/schemas/SkillTable'
          - type: 'null'
          description: 'a learned skill table; default: the shipped one'
        warm_start:
          anyOf:
          - type: string
            maxLength: 64
          - type: 'null'
          title: Warm Start
          description: id of a tune job whose skill table to use (a `tune` with `skill`)
        script:
          anyOf:
          - items:
              oneOf:
              - $ref: '#/components/schemas/MoveForward'
              - $ref: '#/components/schemas/Turn'
              - $ref: '#/components/schemas/Rest'
              discriminator:
                propertyName: command
                mapping:
                  move_forward: '#/components/schemas/MoveForward'
                  rest: '#/components/schemas/Rest'
                  turn: '#/components/schemas/Turn'
            type: array
            maxItems: 200
            minItems: 1
          - type: 'null'
          title: Script
        seek:
          anyOf:
          - $ref: '#/components/schemas/physanim__control__supervisor__Seek'
          - $ref: '#/components/schemas/FloorSeek'
          - type: 'null'
          title: Seek
          description: 'the swimmer: a point in the plane to swim to; the hopper and the biped: a point
            on the floor (x) to go to and stop at'
        obstacles:
          items:
            $ref: '#/components/schemas/physanim__control__graph__obstacles__Obstacle'
          type: array
          maxItems: 16
          title: Obstacles
          description: 'the hopper: boxes on the floor it sees ahead and leaps (a collision fails the
            run)'
        duration:
          type: number
          exclusiveMinimum: 0.0
          title: Duration
          description: longest simulated time (s)
          default: 30.0
        dt:
          type: number
          maximum: 0.01
          minimum: 0.0001
          title: Dt
          description: simulation step (s)
          default: 0.001
        integrator:
          type: string
          enum:
          - rk4
          - euler
          title: Integrator
          default: rk4
        decision_interval:
          type: number
          maximum: 5.0
          minimum: 0.01
          title: Decision Interval
          description: supervisor period (s)
          default: 0.1
        fluid:
          $ref: '#/components/schemas/Fluid'
      additionalProperties: false
      type: object
      required:
      - kind
      title: LocomotionSpec
      description: A creature's skills sequenced by a script, or triggered by what it senses.
      examples:
      - creature: swimmer
        duration: 60.0
        kind: locomotion
        seek:
          arrive_radius: 0.15
          target:
          - -1.0
          - 1.5
          turn_when: 0.35
          velocity: 0.15
    LqrWeights:
      properties:
        position:
          type: number
          maximum: 1000000.0
          exclusiveMinimum: 0.0
          title: Position
          description: per (m or rad)^2 of a coordinate's error
          default: 100.0
        velocity:
          type: number
          maximum: 1000000.0
          minimum: 0.0
          title: Velocity
          description: per (m/s or rad/s)^2
          default: 1.0
        effort:
          type: number
          maximum: 1000000.0
          exclusiveMinimum: 0.0
          title: Effort
          description: per (torque / its limit)^2
          default: 1.0
        final:
          type: number
          maximum: 1000000.0
          minimum: 0.0
          title: Final
          description: the end state's error, as this many seconds of the running cost
          default: 10.0
        iterations:
          type: integer
          maximum: 500.0
          minimum: 0.0
          title: Iterations
          description: 'iLQR iterations for the nominal (0: the gains about the reference itself)'
          default: 100
      additionalProperties: false
      type: object
      title: LqrWeights
      description: 'The LQR''s cost per second: position and velocity errors against effort (torque over
        its limit).'
    MassSpringBody:
      properties:
        name:
          type: string
          maxLength: 64
          minLength: 1
          pattern: ^[A-Za-z_][A-Za-z0-9_.-]*$
          title: Name
        description:
          type: string
          maxLength: 2000
          title: Description
          default: ''
        nodes:
          items:
            $ref: '#/components/schemas/Node'
          type: array
          maxItems: 400
          minItems: 2
          title: Nodes
        springs:
          items:
            $ref: '#/components/schemas/Spring'
          type: array
          maxItems: 2000
          minItems: 1
          title: Springs
        muscles:
          items:
            $ref: '#/components/schemas/Muscle'
          type: array
          maxItems: 200
          title: Muscles
        faces:
          items:
            $ref: '#/components/schemas/Face'
          type: array
          maxItems: 2000
          title: Faces
        head:
          type: string
          maxLength: 64
          minLength: 1
          pattern: ^[A-Za-z_][A-Za-z0-9_.-]*$
          title: Head
          description: the node it swims towards
      additionalProperties: false
      type: object
      required:
      - name
      - nodes
      - springs
      - head
      title: MassSpringBody
      description: Point masses, spring-damper units (some of them muscles) and a surface. See the module's
        docstring.
    Mismatch:
      properties:
        masses:
          additionalProperties:
            type: number
            maximum: 10.0
            minimum: 0.1
          type: object
          title: Masses
          description: body -> factor on its mass and inertia in the simulation only
        pushes:
          items:
            $ref: '#/components/schemas/Push'
          type: array
          maxItems: 16
          title: Pushes
          description: forces on bodies over time windows
      additionalProperties: false
      type: object
      title: Mismatch
      description: How the simulated world differs from the one the controller was designed for (its robustness).
    Model:
      properties:
        name:
          type: string
          maxLength: 64
          minLength: 1
          pattern: ^[A-Za-z_][A-Za-z0-9_.-]*$
          title: Name
        description:
          type: string
          maxLength: 2000
          title: Description
          default: ''
        planar:
          type: boolean
          title: Planar
          description: the figure moves in the x-y plane only (display and tasks use it)
          default: false
        gravity:
          prefixItems:
          - type: number
            maximum: 100.0
            minimum: -100.0
            title: x
          - type: number
            maximum: 100.0
            minimum: -100.0
            title: y
          - type: number
            maximum: 100.0
            minimum: -100.0
            title: z
          type: array
          maxItems: 3
          minItems: 3
          title: Gravity
          description: gravitational acceleration (m/s^2), y up
          default:
          - 0.0
          - -9.81
          - 0.0
        bodies:
          items:
            $ref: '#/components/schemas/Body'
          type: array
          maxItems: 64
          minItems: 1
          title: Bodies
        actuators:
          items:
            $ref: '#/components/schemas/Actuator'
          type: array
          maxItems: 64
          title: Actuators
        ground:
          $ref: '#/components/schemas/GroundContact'
      additionalProperties: false
      type: object
      required:
      - name
      - bodies
      title: Model
      description: 'An articulated figure: bodies, their joints, actuators, gravity and ground contact.'
    ModelCoordinates:
      properties:
        model:
          type: string
          title: Model
        coordinates:
          items:
            $ref: '#/components/schemas/Coordinate'
          type: array
          title: Coordinates
          description: q, in order
        velocities:
          items:
            $ref: '#/components/schemas/Coordinate'
          type: array
          title: Velocities
          description: v (and the generalized forces), in order
      type: object
      required:
      - model
      - coordinates
      - velocities
      title: ModelCoordinates
    ModelImport:
      properties:
        format:
          type: string
          enum:
          - mjcf
          - urdf
          title: Format
        text:
          type: string
          minLength: 1
          title: Text
          description: the file's text (at most 2 MB); files it includes or meshes are not at hand
        name:
          anyOf:
          - type: string
            maxLength: 64
            minLength: 1
            pattern: ^[A-Za-z_][A-Za-z0-9_.-]*$
          - type: 'null'
          title: Name
          description: the name to store it under; default the file's
        contacts:
          anyOf:
          - patternProperties:
              ^[A-Za-z_][A-Za-z0-9_.-]*$:
                items:
                  prefixItems:
                  - type: number
                  - type: number
                  - type: number
                  type: array
                  maxItems: 3
                  minItems: 3
                type: array
            propertyNames:
              maxLength: 64
              minLength: 1
            type: object
          - type: 'null'
          title: Contacts
          description: contact points by body name, in the imported body's frame (m); default the lowest
            points of the colliding shapes of the leaf bodies
      type: object
      required:
      - format
      - text
      title: ModelImport
      description: A model file to import (docs/models.md says what carries over).
    ModelImported:
      properties:
        model:
          $ref: '#/components/schemas/Model'
        warnings:
          items:
            type: string
          type: array
          title: Warnings
          description: what did not carry over, and what was approximated
      type: object
      required:
      - model
      - warnings
      title: ModelImported
    ModelSummary:
      properties:
        name:
          type: string
          title: Name
        description:
          type: string
          title: Description
        planar:
          type: boolean
          title: Planar
          description: moves in the x-y plane only
        bodies:
          type: integer
          title: Bodies
          description: number of bodies
        dofs:
          type: integer
          title: Dofs
          description: degrees of freedom (generalized velocities)
        coordinates:
          type: integer
          title: Coordinates
          description: generalized coordinates (a quaternion counts four)
        actuators:
          type: integer
          title: Actuators
        stored:
          type: boolean
          title: Stored
          description: 'imported and stored (false: a built-in)'
          default: false
      type: object
      required:
      - name
      - description
      - planar
      - bodies
      - dofs
      - coordinates
      - actuators
      title: ModelSummary
    Motion:
      properties:
        kind:
          type: string
          title: Kind
          description: the task kind that produced it
        times:
          items:
            type: number
          type: array
          title: Times
          description: sample times (s)
        coordinates:
          additionalProperties:
            items:
              type: number
            type: array
          type: object
          title: Coordinates
          description: generalized coordinates, one value per sample
        forces:
          additionalProperties:
            items:
              type: number
            type: array
          type: object
          title: Forces
          description: applied generalized forces/torques, one value per sample
        bodies:
          additionalProperties:
            $ref: '#/components/schemas/BodyTrack'
          type: object
          title: Bodies
        model:
          $ref: '#/components/schemas/DisplayModel'
        solver:
          $ref: '#/components/schemas/SolverReport'
        validity:
          additionalProperties:
            anyOf:
            - type: number
            - type: 'null'
          type: object
          title: Validity
          description: 'physical-consistency figures (null: not a number, a figure that could not be computed)'
        checks:
          items:
            $ref: '#/components/schemas/ValidityCheck'
          type: array
          title: Checks
          description: each validity figure with its unit and, where the house has one, its limit and
            verdict (a succeeded job keeps its status when a check fails; the check says so)
        handles:
          items:
            $ref: '#/components/schemas/Handle'
          type: array
          title: Handles
        violated_constraints:
          items:
            $ref: '#/components/schemas/ViolatedConstraint'
          type: array
          title: Violated Constraints
        graph:
          anyOf:
          - $ref: '#/components/schemas/GraphTrace'
          - type: 'null'
          description: the control graph and its active state over time, for motions a control graph made
        network:
          anyOf:
          - $ref: '#/components/schemas/NetworkTrace'
          - type: 'null'
          description: the sensor-actuator network and its nodes' outputs over time, for motions a network
            made
        surface:
          anyOf:
          - $ref: '#/components/schemas/SurfaceTrace'
          - type: 'null'
          description: the skin and muscles of a deforming body, for motions of a mass-spring body
        control_points:
          anyOf:
          - $ref: '#/components/schemas/ControlPoints'
          - type: 'null'
          description: the control points of a control-point (bspline) spacetime solution
        seams:
          items:
            $ref: '#/components/schemas/Seam'
          type: array
          title: Seams
          description: where the parts of a composed motion meet
        ghosts:
          items:
            $ref: '#/components/schemas/Ghost'
          type: array
          title: Ghosts
          description: baselines drawn beside the result
        solver_state:
          anyOf:
          - additionalProperties: true
            type: object
          - type: 'null'
          title: Solver State
          description: 'what the solve found beside the motion: the structure it solved and whether it
            was warm-started, a tuned controller, a skill table, a graph''s numbers (what a later job
            warm-starts from stays on the server, beside the result)'
      type: object
      required:
      - kind
      - times
      - coordinates
      - forces
      - bodies
      - model
      - solver
      title: Motion
      description: The result of every task.
    MotionCapture:
      properties:
        bvh:
          type: string
          maxLength: 50000000
          minLength: 1
          title: Bvh
          description: the BVH file's text
        mapping:
          additionalProperties:
            type: string
          type: object
          title: Mapping
          description: BVH joint name -> model joint name, for the joints called otherwise in the clip;
            other BVH joints match by name, and BVH joints no model joint takes are ignored
        scale:
          type: number
          maximum: 1000.0
          exclusiveMinimum: 0.0
          title: Scale
          description: metres per BVH length unit (0.01 for a clip in centimetres)
          default: 1.0
      additionalProperties: false
      type: object
      required:
      - bvh
      title: MotionCapture
      description: 'A motion given as a BVH clip (a motion-capture file, or physanim''s own BVH export),
        its joints mapped

        onto the model''s by name.'
    MotionReference:
      properties:
        job:
          anyOf:
          - type: string
            maxLength: 64
            minLength: 1
          - type: 'null'
          title: Job
          description: id of a finished job whose Motion to track (instead of times/coordinates)
        times:
          anyOf:
          - items:
              type: number
            type: array
            maxItems: 200000
            minItems: 2
          - type: 'null'
          title: Times
          description: s, increasing
        coordinates:
          anyOf:
          - additionalProperties:
              items:
                type: number
              type: array
            type: object
          - type: 'null'
          title: Coordinates
          description: coordinate name -> value per sample (rad or m)
        interpolation:
          type: string
          enum:
          - linear
          - cubic
          title: Interpolation
          default: cubic
        torques:
          anyOf:
          - additionalProperties:
              items:
                type: number
              type: array
            type: object
          - type: 'null'
          title: Torques
          description: 'actuator name -> torque per sample (N m, gear included): the motion''s own, fed
            forward by ''lqr''; copied from a job''s Motion with its coordinates'
      additionalProperties: false
      type: object
      title: MotionReference
      description: 'Joint trajectories sampled in time: given as samples, or as another job''s id (`job`),
        whose Motion''s

        coordinates the server copies in here when the job is submitted (so the spec keeps what it tracked).'
    MoveForward:
      properties:
        command:
          type: string
          const: move_forward
          title: Command
        velocity:
          type: number
          maximum: 5.0
          exclusiveMinimum: 0.0
          title: Velocity
          description: m/s
        duration:
          type: number
          maximum: 600.0
          exclusiveMinimum: 0.0
          title: Duration
          description: s
      additionalProperties: false
      type: object
      required:
      - command
      - velocity
      - duration
      title: MoveForward
    Muscle:
      properties:
        name:
          type: string
          maxLength: 64
          minLength: 1
          pattern: ^[A-Za-z_][A-Za-z0-9_.-]*$
          title: Name
        spring:
          type: string
          maxLength: 64
          minLength: 1
          pattern: ^[A-Za-z_][A-Za-z0-9_.-]*$
          title: Spring
          description: the spring that contracts
        contraction:
          type: number
          maximum: 0.9
          exclusiveMinimum: 0.0
          title: Contraction
          description: rest length at full activation, as a fraction less than at rest
          default: 0.3
        segment:
          anyOf:
          - type: string
            maxLength: 64
            minLength: 1
            pattern: ^[A-Za-z_][A-Za-z0-9_.-]*$
          - type: 'null'
          title: Segment
          description: the body segment it bends (a swim controller drives a segment's muscles on one
            side together)
        side:
          anyOf:
          - type: string
            enum:
            - left
            - right
          - type: 'null'
          title: Side
          description: the side of the body it pulls
        level:
          anyOf:
          - type: string
            enum:
            - top
            - bottom
          - type: 'null'
          title: Level
          description: above or below the body's midline (a pitch command drives them apart)
      additionalProperties: false
      type: object
      required:
      - name
      - spring
      title: Muscle
    Network:
      properties:
        hidden:
          type: integer
          maximum: 16.0
          minimum: 0.0
          title: Hidden
          description: hidden nodes
        weights:
          items:
            items:
              type: number
            type: array
          type: array
          maxItems: 48
          minItems: 1
          title: Weights
          description: 'rows: hidden then actuator nodes; columns: sensors, hidden, actuator nodes; each
            in [-2, 2]'
        thresholds:
          items:
            type: number
          type: array
          maxItems: 48
          minItems: 1
          title: Thresholds
          description: per row (node)
        delays:
          items:
            type: number
          type: array
          maxItems: 48
          minItems: 1
          title: Delays
          description: per row (node), s
        hysteresis:
          type: number
          maximum: 2.0
          minimum: 0.0
          title: Hysteresis
          description: half-width of each threshold's band
          default: 0.1
        nodes:
          anyOf:
          - items:
              type: string
            type: array
            maxItems: 64
          - type: 'null'
          title: Nodes
          description: the nodes' names (sensors, hidden h1.., servoed joints), as a found network states
            them; checked if given
      additionalProperties: false
      type: object
      required:
      - hidden
      - weights
      - thresholds
      - delays
      title: Network
      description: 'The numbers of a network for a creature of S sensors and A servos (its rows: hidden
        + A, columns:

        S + hidden + A).'
    NetworkEdge:
      properties:
        source:
          type: string
          title: Source
        target:
          type: string
          title: Target
        weight:
          type: number
          title: Weight
      type: object
      required:
      - source
      - target
      - weight
      title: NetworkEdge
      description: 'A weighted connection: the source node''s output, times the weight, into the target
        node''s sum.'
    NetworkNode:
      properties:
        name:
          type: string
          title: Name
        kind:
          type: string
          enum:
          - sensor
          - hidden
          - actuator
          title: Kind
      type: object
      required:
      - name
      - kind
      title: NetworkNode
      description: A node of a sensor-actuator network.
    NetworkTrace:
      properties:
        nodes:
          items:
            $ref: '#/components/schemas/NetworkNode'
          type: array
          title: Nodes
        edges:
          items:
            $ref: '#/components/schemas/NetworkEdge'
          type: array
          title: Edges
        activity:
          items:
            items:
              type: integer
            type: array
          type: array
          title: Activity
          description: per node (in `nodes` order), its output, 0 or 1, per sample
        hidden:
          type: integer
          title: Hidden
        weights:
          items:
            items:
              type: number
            type: array
          type: array
          title: Weights
          description: 'rows: hidden then actuator nodes; columns: every node'
        thresholds:
          items:
            type: number
          type: array
          title: Thresholds
        delays:
          items:
            type: number
          type: array
          title: Delays
          description: s
        hysteresis:
          type: number
          title: Hysteresis
      type: object
      required:
      - nodes
      - edges
      - activity
      - hidden
      - weights
      - thresholds
      - delays
      - hysteresis
      title: NetworkTrace
      description: 'A sensor-actuator network and its nodes'' outputs over the motion (for drawing, lighting
        and editing:

        the numbers are the network''s own, as a spec''s `network` takes them).'
    Node:
      properties:
        name:
          type: string
          maxLength: 64
          minLength: 1
          pattern: ^[A-Za-z_][A-Za-z0-9_.-]*$
          title: Name
        position:
          prefixItems:
          - type: number
            maximum: 100.0
            minimum: -100.0
            title: x
          - type: number
            maximum: 100.0
            minimum: -100.0
            title: y
          - type: number
            maximum: 100.0
            minimum: -100.0
            title: z
          type: array
          maxItems: 3
          minItems: 3
          title: Position
          description: rest position in the world (m)
        mass:
          type: number
          maximum: 10000.0
          exclusiveMinimum: 0.0
          title: Mass
          description: kg
        damping:
          type: number
          maximum: 10000.0
          minimum: 0.0
          title: Damping
          description: 'gamma: viscous damping against still surroundings (N s/m)'
          default: 0.0
        buoyancy:
          type: number
          maximum: 10000.0
          minimum: -10000.0
          title: Buoyancy
          description: 'net upward force on this node in water: its share of buoyancy less its weight
            (N)'
          default: 0.0
      additionalProperties: false
      type: object
      required:
      - name
      - position
      - mass
      title: Node
    Objective:
      properties:
        type:
          type: string
          enum:
          - torque_squared
          - mechanical_power
          - torque_smoothness
          - duration
          - contact_force_squared
          title: Type
        weight:
          type: number
          maximum: 100000000.0
          minimum: 0.0
          title: Weight
          description: weight of the term (dimensionless)
          default: 1.0
      additionalProperties: false
      type: object
      required:
      - type
      title: Objective
      description: 'One weighted term of the cost (each a time integral, so grids of any size compare).


        torque_squared: int |u|^2 dt ("as lazy as possible", N^2 m^2 s); mechanical_power:

        int sum_j (u_j qdot_j)^2 dt (W^2 s, smooth); torque_smoothness: int |du/dt|^2 dt;

        duration: the total time (s); contact_force_squared: int |f_contact|^2 dt (N^2 s).'
    ObjectiveTerm:
      properties:
        type:
          type: string
          enum:
          - distance
          - speed
          - turn_rate
          - heading
          - effort
          - tracking
          - upright
          - reach
          - height
          title: Type
        weight:
          type: number
          maximum: 1000000.0
          minimum: -1000000.0
          title: Weight
          description: 'multiplies the term (dimension: 1/term)'
          default: 1.0
        value:
          type: number
          maximum: 1000.0
          minimum: -1000.0
          title: Value
          description: 'speed: m/s; turn_rate: rad/s; heading: rad; upright, height: the coordinate''s
            (m or rad)'
          default: 0.0
        target:
          anyOf:
          - prefixItems:
            - type: number
              title: x
            - type: number
              title: y
            - type: number
              title: z
            type: array
            maxItems: 3
            minItems: 3
          - type: 'null'
          title: Target
          description: 'reach: point in the world (m)'
        coordinate:
          anyOf:
          - type: string
            maxLength: 200
          - type: 'null'
          title: Coordinate
          description: 'distance, speed, upright, height: a coordinate of the model, e.g. ''base_x'' (upright
            needs one)'
        object:
          anyOf:
          - type: string
            maxLength: 200
          - type: 'null'
          title: Object
          description: 'tracking: the tracked object''s name; default every tracked object'
        after:
          type: number
          maximum: 1000.0
          minimum: 0.0
          title: After
          description: measure from this time on (s)
          default: 0.0
      additionalProperties: false
      type: object
      required:
      - type
      title: ObjectiveTerm
      description: 'One term. distance: minus the travel (m) of `coordinate`, or of the centre of mass
        along the initial

        heading; speed: (mean rate of `coordinate`, or forward speed of the centre of mass, - value)^2

        ((m/s)^2); turn_rate: (heading rate - value)^2 ((rad/s)^2); heading: (final heading - value)^2

        (rad^2); effort: mean squared applied torque (N^2 m^2); tracking: mean squared tracking error
        of

        `object` (or the sum over every tracked object; m^2 or rad^2); upright: mean squared deviation
        of

        `coordinate` from value; reach: squared distance of the centre of mass from `target` at the end

        (m^2); height: mean squared shortfall of `coordinate` (or the centre of mass''s height) below
        value

        (m^2), 0 while it stays above, so a fall costs.'
    ObstacleSpec:
      properties:
        height:
          type: number
          maximum: 0.5
          exclusiveMinimum: 0.0
          title: Height
          description: height of the box to clear (m)
        x:
          anyOf:
          - type: number
            maximum: 1.5
            minimum: -1.5
          - type: 'null'
          title: X
          description: its centre (m); default half-way
        width:
          type: number
          maximum: 0.5
          exclusiveMinimum: 0.0
          title: Width
          description: its extent along x (m)
          default: 0.04
      additionalProperties: false
      type: object
      required:
      - height
      title: ObstacleSpec
    OscillatorSpec:
      properties:
        type:
          type: string
          const: oscillator
          title: Type
          default: oscillator
        amplitude:
          anyOf:
          - type: number
          - items:
              type: number
            type: array
          title: Amplitude
          description: rad, per joint or one for all
          default: 0.3
        frequency:
          type: number
          maximum: 10.0
          minimum: 0.0
          title: Frequency
          description: Hz, shared by the joints
          default: 1.0
        phase:
          anyOf:
          - type: number
          - items:
              type: number
            type: array
          title: Phase
          description: rad, per joint or one for all
          default: 0.0
        offset:
          anyOf:
          - type: number
          - items:
              type: number
            type: array
          title: Offset
          description: rad, per joint or one for all
          default: 0.0
        servo:
          $ref: '#/components/schemas/physanim__control__creatures__Servo'
      additionalProperties: false
      type: object
      title: OscillatorSpec
      description: 'A gait as data: per-joint sinusoids target_j = offset_j + amplitude_j sin(2 pi f t
        + phase_j),

        followed by a joint PD servo. A scalar applies to every joint.'
    PD:
      properties:
        type:
          type: string
          const: pd
          title: Type
        joint:
          type: string
          title: Joint
        target:
          anyOf:
          - type: number
          - type: string
          title: Target
          description: rad (m for a slider)
          default: 0.0
        kp:
          anyOf:
          - type: number
          - type: string
          title: Kp
          description: N m/rad (N/m)
          default: 300.0
        kd:
          anyOf:
          - type: number
          - type: string
          title: Kd
          description: N m s/rad (N s/m)
          default: 30.0
        frame:
          type: string
          enum:
          - joint
          - world
          title: Frame
          default: joint
        balance:
          anyOf:
          - $ref: '#/components/schemas/Balance'
          - type: 'null'
      additionalProperties: false
      type: object
      required:
      - type
      - joint
      title: PD
      description: 'tau = kp (target - angle) - kd rate at an actuated joint; frame world: angle is the
        world pitch of the

        body the joint moves (planar figures), so a swing hip holds its thigh against the vertical.'
    Particle:
      properties:
        type:
          type: string
          const: particle
          title: Type
        name:
          type: string
          maxLength: 32
          minLength: 1
          pattern: ^[A-Za-z_][A-Za-z0-9_]*$
          title: Name
        mass:
          type: number
          maximum: 10000.0
          exclusiveMinimum: 0.0
          title: Mass
          description: kg
          default: 1.0
        start:
          prefixItems:
          - type: number
            title: x
          - type: number
            title: y
          - type: number
            title: z
          type: array
          maxItems: 3
          minItems: 3
          title: Start
          description: initial position (m)
          default:
          - 0.0
          - 0.0
          - 0.0
        velocity:
          prefixItems:
          - type: number
            title: x
          - type: number
            title: y
          - type: number
            title: z
          type: array
          maxItems: 3
          minItems: 3
          title: Velocity
          description: initial velocity (m/s)
          default:
          - 0.0
          - 0.0
          - 0.0
        target:
          anyOf:
          - $ref: '#/components/schemas/KeyframedPath'
          - type: 'null'
          description: keyframed [x, y, z] (m); none for a formation member, which follows its leader
        servo:
          $ref: '#/components/schemas/Gains'
        max_force:
          type: number
          maximum: 1000000.0
          exclusiveMinimum: 0.0
          title: Max Force
          description: thrust limit per axis (N)
          default: 1000.0
        radius:
          type: number
          maximum: 10.0
          exclusiveMinimum: 0.0
          title: Radius
          description: display radius (m)
          default: 0.05
      additionalProperties: false
      type: object
      required:
      - type
      - name
      title: Particle
    ParticleSpec:
      properties:
        kind:
          type: string
          const: particle
          title: Kind
        mass:
          type: number
          maximum: 1000000.0
          exclusiveMinimum: 0.0
          title: Mass
          description: particle mass (kg)
          default: 1.0
        start:
          type: number
          maximum: 10000.0
          minimum: -10000.0
          title: Start
          description: position A at t = 0 (m)
          default: 0.0
        end:
          type: number
          maximum: 10000.0
          minimum: -10000.0
          title: End
          description: position B at t = duration (m)
          default: 1.0
        duration:
          type: number
          exclusiveMinimum: 0.0
          title: Duration
          description: time to go from A to B (s)
          default: 1.0
        steps:
          type: integer
          minimum: 3.0
          title: Steps
          description: number of time samples n
          default: 100
        rest_at_ends:
          type: boolean
          title: Rest At Ends
          description: zero velocity at both ends
          default: true
        gravity:
          type: number
          maximum: 1000.0
          minimum: -1000.0
          title: Gravity
          description: acceleration of gravity along the axis (m/s^2)
          default: 0.0
        solver:
          type: string
          enum:
          - ipopt
          - seed-sqp
          title: Solver
          description: optimizer
          default: ipopt
        max_force:
          anyOf:
          - type: number
            exclusiveMinimum: 0.0
          - type: 'null'
          title: Max Force
          description: bound on |f_i| (N); ipopt only
      additionalProperties: false
      type: object
      required:
      - kind
      title: ParticleSpec
      description: A 1D particle from `start` to `end` in `duration`, minimizing the sum of squared forces.
    Periodic:
      properties:
        name:
          anyOf:
          - type: string
            maxLength: 80
          - type: 'null'
          title: Name
          description: name of the constraint in reports
        type:
          type: string
          const: periodic
          title: Type
        coordinates:
          anyOf:
          - items:
              type: string
            type: array
          - type: 'null'
          title: Coordinates
          description: 'default: all coordinates'
        velocities:
          type: boolean
          title: Velocities
          description: also v(end) = v(start)
          default: true
        offsets:
          additionalProperties:
            type: number
            maximum: 10000.0
            minimum: -10000.0
          type: object
          title: Offsets
          description: coordinate -> q(end) - q(start) (m or rad)
          x-coordinates: q
      additionalProperties: false
      type: object
      required:
      - type
      title: Periodic
      description: 'The motion ends where it started: q(end) - q(start) = offset for these coordinates,
        and velocities equal.'
    Phase:
      properties:
        name:
          type: string
          maxLength: 40
          minLength: 1
          pattern: ^[A-Za-z_][A-Za-z0-9_-]*$
          title: Name
        contacts:
          items:
            type: string
          type: array
          title: Contacts
          description: contact points held on the ground; [] is flight
        steps:
          type: integer
          maximum: 2000.0
          minimum: 1.0
          title: Steps
          description: time steps (intervals) in this phase
        duration:
          anyOf:
          - type: number
            maximum: 1000.0
            exclusiveMinimum: 0.0
          - type: 'null'
          title: Duration
          description: 's; None: free within the bounds'
        min_duration:
          anyOf:
          - type: number
            maximum: 1000.0
            exclusiveMinimum: 0.0
          - type: 'null'
          title: Min Duration
          description: s, for a free duration
        max_duration:
          anyOf:
          - type: number
            maximum: 1000.0
            exclusiveMinimum: 0.0
          - type: 'null'
          title: Max Duration
          description: s, for a free duration
        impact:
          type: boolean
          title: Impact
          description: 'touching down into this phase is a perfectly inelastic impact; false: the points
            must arrive at rest (a soft landing)'
          default: true
      additionalProperties: false
      type: object
      required:
      - name
      - steps
      title: Phase
      description: 'An interval of the contact schedule: which contact points are on the ground (none:
        flight).'
    PointConstraint:
      properties:
        name:
          anyOf:
          - type: string
            maxLength: 80
          - type: 'null'
          title: Name
          description: name of the constraint in reports
        type:
          type: string
          const: point
          title: Type
        elastic:
          type: boolean
          title: Elastic
          description: may be violated at a cost (then reported as infeasible)
          default: false
        body:
          type: string
          title: Body
        point:
          prefixItems:
          - type: number
            maximum: 10000.0
            minimum: -10000.0
            title: x
          - type: number
            maximum: 10000.0
            minimum: -10000.0
            title: y
          - type: number
            maximum: 10000.0
            minimum: -10000.0
            title: z
          type: array
          maxItems: 3
          minItems: 3
          title: Point
          description: the point in the body's frame (m)
          default:
          - 0.0
          - 0.0
          - 0.0
        at:
          anyOf:
          - type: string
            maxLength: 80
            minLength: 1
          - type: number
            maximum: 10000.0
            minimum: 0.0
          title: At
        position:
          additionalProperties:
            type: number
            maximum: 10000.0
            minimum: -10000.0
          propertyNames:
            enum:
            - x
            - y
            - z
          type: object
          title: Position
          description: world axis -> coordinate (m)
        velocity:
          additionalProperties:
            type: number
            maximum: 10000.0
            minimum: -10000.0
          propertyNames:
            enum:
            - x
            - y
            - z
          type: object
          title: Velocity
          description: world axis -> velocity (m/s)
      additionalProperties: false
      type: object
      required:
      - type
      - body
      - at
      title: PointConstraint
      description: Position (m) and/or velocity (m/s) in the world of a point fixed in a body, at an event.
    PoseConstraint:
      properties:
        name:
          anyOf:
          - type: string
            maxLength: 80
          - type: 'null'
          title: Name
          description: name of the constraint in reports
        type:
          type: string
          const: pose
          title: Type
        elastic:
          type: boolean
          title: Elastic
          description: may be violated at a cost (then reported as infeasible)
          default: false
        at:
          anyOf:
          - type: string
            maxLength: 80
            minLength: 1
          - type: number
            maximum: 10000.0
            minimum: 0.0
          title: At
        q:
          additionalProperties:
            type: number
            maximum: 10000.0
            minimum: -10000.0
          type: object
          title: Q
          description: coordinate name -> value (rad or m)
          x-coordinates: q
        v:
          additionalProperties:
            type: number
            maximum: 10000.0
            minimum: -10000.0
          type: object
          title: V
          description: velocity name -> value (rad/s or m/s)
          x-coordinates: v
      additionalProperties: false
      type: object
      required:
      - type
      - at
      title: PoseConstraint
      description: Generalized coordinates (rad or m) and velocities (rad/s or m/s) at an event.
    ProgressPublic:
      properties:
        iteration:
          type: integer
          title: Iteration
        objective:
          anyOf:
          - type: number
          - type: 'null'
          title: Objective
        constraint_violation:
          anyOf:
          - type: number
          - type: 'null'
          title: Constraint Violation
        message:
          type: string
          title: Message
          default: ''
      type: object
      required:
      - iteration
      title: ProgressPublic
    Push:
      properties:
        body:
          type: string
          maxLength: 64
          minLength: 1
          title: Body
          description: body of the model, pushed at its origin
        force:
          prefixItems:
          - type: number
            title: x
          - type: number
            title: y
          - type: number
            title: z
          type: array
          maxItems: 3
          minItems: 3
          title: Force
          description: world frame (N)
        start:
          type: number
          maximum: 10000.0
          minimum: 0.0
          title: Start
          description: s
        duration:
          type: number
          maximum: 10000.0
          exclusiveMinimum: 0.0
          title: Duration
          description: s
      additionalProperties: false
      type: object
      required:
      - body
      - force
      - start
      - duration
      title: Push
    PushSpec:
      properties:
        body:
          type: string
          title: Body
          description: a body of the model, e.g. 'torso'
        force:
          prefixItems:
          - type: number
          - type: number
          - type: number
          type: array
          maxItems: 3
          minItems: 3
          title: Force
          description: '[fx, fy, fz] (N), world frame, y up'
        start:
          type: number
          minimum: 0.0
          title: Start
          description: s
        duration:
          type: number
          maximum: 10.0
          exclusiveMinimum: 0.0
          title: Duration
          description: s
      additionalProperties: false
      type: object
      required:
      - body
      - force
      - start
      - duration
      title: PushSpec
      description: An external force on a body's centre of mass, world frame, during [start, start + duration).
    RefineSpec:
      properties:
        levels:
          type: integer
          maximum: 6.0
          minimum: 1.0
          title: Levels
          description: solves, the first on the coarse space
          default: 3
        tolerance:
          type: number
          maximum: 1000000.0
          exclusiveMinimum: 0.0
          title: Tolerance
          description: 'N m (or N): a span is split when the equations of motion miss by more than this
            between its nodes'
          default: 1.0
      additionalProperties: false
      type: object
      title: RefineSpec
      description: 'Hierarchical refinement (Liu, Gortler & Cohen 1994): solve on few control points,
        then split the spans

        where the motion between collocation nodes still breaks the equations of motion, and solve again.'
    Rest:
      properties:
        command:
          type: string
          const: rest
          title: Command
        duration:
          type: number
          maximum: 600.0
          exclusiveMinimum: 0.0
          title: Duration
          description: s
      additionalProperties: false
      type: object
      required:
      - command
      - duration
      title: Rest
    Samples:
      properties:
        times:
          items:
            type: number
          type: array
          minItems: 1
          title: Times
          description: sample times (s), strictly increasing
        values:
          additionalProperties:
            items:
              type: number
            type: array
          type: object
          title: Values
          description: name -> one value per sample time
      additionalProperties: false
      type: object
      required:
      - times
      title: Samples
      description: 'A signal given as samples: `times` and one value per time for each name, interpolated
        piecewise

        linearly in between and held at the first and last values outside.'
    SanCreature:
      properties:
        model:
          anyOf:
          - type: string
          - $ref: '#/components/schemas/Model'
          description: a built-in model's name or a whole model inline
        sensors:
          items:
            oneOf:
            - $ref: '#/components/schemas/ContactSensor'
            - $ref: '#/components/schemas/AngleSensor'
            discriminator:
              propertyName: type
              mapping:
                angle: '#/components/schemas/AngleSensor'
                contact: '#/components/schemas/ContactSensor'
          type: array
          maxItems: 32
          minItems: 1
          title: Sensors
        servos:
          items:
            $ref: '#/components/schemas/physanim__control__san__creature__Servo'
          type: array
          maxItems: 32
          minItems: 1
          title: Servos
          description: one per actuator node
        hidden:
          type: integer
          maximum: 16.0
          minimum: 0.0
          title: Hidden
          description: hidden nodes of a network the search makes
          default: 4
        forward:
          type: string
          title: Forward
          description: the coordinate whose travel counts (m)
          default: base_x
        body_length:
          type: number
          maximum: 100.0
          exclusiveMinimum: 0.0
          title: Body Length
          description: 'm: distances are also said in body lengths'
        q0:
          additionalProperties:
            type: number
          type: object
          title: Q0
          description: initial coordinates (others neutral)
        fall:
          items:
            $ref: '#/components/schemas/Fall'
          type: array
          maxItems: 16
          title: Fall
        ground:
          anyOf:
          - $ref: '#/components/schemas/GroundContact'
          - type: 'null'
          description: default the model's own
      additionalProperties: false
      type: object
      required:
      - model
      - sensors
      - servos
      - body_length
      title: SanCreature
      description: What a sensor-actuator network controls.
    SanSpec:
      properties:
        kind:
          type: string
          const: san
          title: Kind
        creature:
          anyOf:
          - type: string
          - $ref: '#/components/schemas/SanCreature'
          description: a built-in creature (luxo, biped, quadruped, worm, kangaroo) or one inline
        duration:
          type: number
          exclusiveMinimum: 0.0
          title: Duration
          description: simulated time of a trial (s)
          default: 20.0
        dt:
          type: number
          maximum: 0.005
          minimum: 0.0001
          title: Dt
          description: simulation step, also the network's (s)
          default: 0.001
        integrator:
          type: string
          enum:
          - rk4
          - euler
          title: Integrator
          description: RK4, or semi-implicit Euler (stable on these light creatures at half the step)
          default: rk4
        network:
          anyOf:
          - $ref: '#/components/schemas/Network'
          - type: 'null'
          description: 'a network to run (a found one: a search''s solver_state.network); without it,
            a network is searched for'
        search:
          anyOf:
          - $ref: '#/components/schemas/SearchSettings'
          - type: 'null'
          description: how to search (default settings if neither this nor `network` is given)
        output_every:
          anyOf:
          - type: integer
            maximum: 1000000.0
            minimum: 1.0
          - type: 'null'
          title: Output Every
          description: 'keep every k-th step in the Motion (and the last); default: at most 2001 samples'
      additionalProperties: false
      type: object
      required:
      - kind
      - creature
      title: SanSpec
      description: Run a sensor-actuator network on a creature, or search for one that moves it forward.
      examples:
      - creature: quadruped
        kind: san
        search:
          iterations: 10
          random: 100
          seed: 3
    Script:
      properties:
        mode:
          type: string
          const: script
          title: Mode
          default: script
        steps:
          items:
            $ref: '#/components/schemas/ScriptStep'
          type: array
          maxItems: 256
          minItems: 1
          title: Steps
      additionalProperties: false
      type: object
      required:
      - steps
      title: Script
    ScriptStep:
      properties:
        skill:
          type: string
          enum:
          - swim
          - turn
          title: Skill
        speed:
          type: number
          maximum: 10.0
          exclusiveMinimum: 0.0
          title: Speed
          description: m/s
        angle:
          anyOf:
          - type: number
            maximum: 360.0
            minimum: -360.0
          - type: 'null'
          title: Angle
          description: 'turn: degrees, positive left'
        duration:
          anyOf:
          - type: number
            maximum: 600.0
            exclusiveMinimum: 0.0
          - type: 'null'
          title: Duration
          description: 'swim: seconds'
      additionalProperties: false
      type: object
      required:
      - skill
      - speed
      title: ScriptStep
    Seam:
      properties:
        time:
          type: number
          title: Time
          description: s
        label:
          type: string
          title: Label
      type: object
      required:
      - time
      - label
      title: Seam
      description: An instant where one part of a composed motion meets the next (a clip and a transition).
    SearchSettings:
      properties:
        seed:
          type: integer
          maximum: 2147483647.0
          minimum: 0.0
          title: Seed
          description: same seed, same network
          default: 1
        random:
          type: integer
          maximum: 100000.0
          minimum: 1.0
          title: Random
          description: 'phase 1: random networks generated and tested'
          default: 200
        method:
          type: string
          enum:
          - cma
          - anneal
          title: Method
          description: 'phase 2: CMA-ES (found walking networks from more seeds than annealing on the
            same budget: docs/san.md) or simulated annealing'
          default: cma
        iterations:
          type: integer
          maximum: 10000.0
          minimum: 0.0
          title: Iterations
          description: 'phase 2: rounds (0: phase 1 only)'
          default: 20
        proposals:
          type: integer
          maximum: 256.0
          minimum: 2.0
          title: Proposals
          description: 'phase 2: networks tried per round'
          default: 8
        step:
          type: number
          maximum: 2.0
          exclusiveMinimum: 0.0
          title: Step
          description: 'phase 2: perturbation of a weight (its units; a threshold''s is half of it, a
            delay''s a fifth in s); CMA-ES: its initial step over 4'
          default: 0.2
        temperature:
          type: number
          maximum: 100.0
          minimum: 0.0
          title: Temperature
          description: 'annealing: initial temperature, in body lengths of score'
          default: 0.1
        cooling:
          type: number
          maximum: 1.0
          exclusiveMinimum: 0.0
          title: Cooling
          description: 'annealing: temperature factor per round'
          default: 0.85
        hidden:
          anyOf:
          - type: integer
            maximum: 16.0
            minimum: 0.0
          - type: 'null'
          title: Hidden
          description: hidden nodes; default the creature's
        hysteresis:
          type: number
          maximum: 2.0
          minimum: 0.0
          title: Hysteresis
          description: of every node's threshold
          default: 0.1
        processes:
          anyOf:
          - type: integer
            maximum: 64.0
            minimum: 1.0
          - type: 'null'
          title: Processes
          description: trial processes; default the cores
      additionalProperties: false
      type: object
      title: SearchSettings
      description: How a network is searched for.
    SecondClip:
      properties:
        job:
          anyOf:
          - type: string
            maxLength: 64
          - type: 'null'
          title: Job
          description: id of a finished job whose Motion this is
        times:
          anyOf:
          - items:
              type: number
            type: array
            maxItems: 20000
            minItems: 4
          - type: 'null'
          title: Times
          description: s, increasing
        coordinates:
          anyOf:
          - additionalProperties:
              items:
                type: number
              type: array
            type: object
          - type: 'null'
          title: Coordinates
          description: coordinate -> value per time
        enter:
          type: number
          maximum: 10000.0
          minimum: 0.0
          title: Enter
          description: 's, in this clip''s time: where the transition ends'
      additionalProperties: false
      type: object
      required:
      - enter
      title: SecondClip
    SeparationRule:
      properties:
        type:
          type: string
          const: separation
          title: Type
        radius:
          type: number
          maximum: 100.0
          exclusiveMinimum: 0.0
          title: Radius
          description: particles closer than this push apart (m)
          default: 0.5
        stiffness:
          type: number
          maximum: 1000000.0
          minimum: 0.0
          title: Stiffness
          description: N/m of overlap
          default: 200.0
      additionalProperties: false
      type: object
      required:
      - type
      title: SeparationRule
    SimulateSpec:
      properties:
        kind:
          type: string
          const: simulate
          title: Kind
        model:
          anyOf:
          - type: string
          - $ref: '#/components/schemas/Model'
          description: a built-in model's name (GET /api/models) or a whole model inline
          default: double_pendulum
        q0:
          anyOf:
          - additionalProperties:
              type: number
            type: object
          - items:
              type: number
            type: array
          - type: 'null'
          title: Q0
          description: 'initial coordinates (m, rad; quaternions [w, x, y, z]): a mapping coordinate name
            -> value (others neutral) or one value per coordinate; default the neutral configuration'
          x-coordinates: q
        v0:
          anyOf:
          - additionalProperties:
              type: number
            type: object
          - items:
              type: number
            type: array
          - type: 'null'
          title: V0
          description: 'initial velocities (m/s, rad/s): a mapping velocity name -> value (others zero)
            or one value per velocity; default at rest'
          x-coordinates: v
        duration:
          type: number
          exclusiveMinimum: 0.0
          title: Duration
          description: simulated time (s)
          default: 2.0
        dt:
          type: number
          maximum: 0.1
          exclusiveMinimum: 0.0
          title: Dt
          description: time step (s)
          default: 0.001
        integrator:
          type: string
          enum:
          - rk4
          - euler
          title: Integrator
          description: classical RK4 or semi-implicit Euler
          default: rk4
        contact:
          type: boolean
          title: Contact
          description: the ground plane y = 0 pushes on the model's contact points
          default: true
        ground:
          anyOf:
          - $ref: '#/components/schemas/GroundContact'
          - type: 'null'
          description: ground stiffness, damping and friction; default the model's own
        controls:
          anyOf:
          - $ref: '#/components/schemas/Samples'
          - type: 'null'
          description: 'actuator controls over time: times (s) and values per actuator name (N m or N,
            before the gear); none: unactuated'
          x-series:
            layout: samples
            min_samples: 1
            motion: forces
        output_every:
          anyOf:
          - type: integer
            maximum: 1000000.0
            minimum: 1.0
          - type: 'null'
          title: Output Every
          description: 'keep every k-th step in the Motion (and the last); default: at most 2001 samples'
      additionalProperties: false
      type: object
      required:
      - kind
      title: SimulateSpec
      description: Simulate a figure from an initial state under actuator controls over time (or none).
      examples:
      - duration: 5.0
        kind: simulate
        model: double_pendulum
        q0:
        - 1.2
        - -0.6
        v0:
        - 0.0
        - 1.0
    SkillGrid:
      properties:
        velocities:
          items:
            type: number
          type: array
          maxItems: 16
          minItems: 1
          title: Velocities
          description: grid of forward speeds (m/s)
        turn_rate:
          anyOf:
          - type: number
            maximum: 5.0
            exclusiveMinimum: 0.0
          - type: 'null'
          title: Turn Rate
          description: learn turn at this rate (rad/s)
      additionalProperties: false
      type: object
      required:
      - velocities
      title: SkillGrid
    SkillSettings:
      properties:
        speeds:
          anyOf:
          - items:
              type: number
            type: array
            maxItems: 12
            minItems: 1
          - type: 'null'
          title: Speeds
          description: 'grid speeds below the fastest (m/s); default: 0.4 to 0.9 of the fastest'
        turn_rate:
          type: number
          maximum: 5.0
          exclusiveMinimum: 0.0
          title: Turn Rate
          description: the turn learned at each speed (rad/s)
          default: 0.5
      additionalProperties: false
      type: object
      title: SkillSettings
    SkillTable:
      properties:
        creature:
          type: string
          title: Creature
        move_forward:
          items:
            $ref: '#/components/schemas/ForwardEntry'
          type: array
          title: Move Forward
        turn:
          items:
            $ref: '#/components/schemas/TurnEntry'
          type: array
          title: Turn
      additionalProperties: false
      type: object
      required:
      - creature
      title: SkillTable
      description: 'A creature''s learned skills: gaits at grid velocities, interpolated in between.'
    SolverReport:
      properties:
        name:
          type: string
          title: Name
          description: solver used, e.g. 'ipopt' or 'seed-sqp'
        status:
          type: string
          enum:
          - succeeded
          - infeasible
          - iteration_limit
          - cancelled
          - failed
          title: Status
        return_status:
          type: string
          title: Return Status
          description: the solver's own words, e.g. IPOPT's 'Solve_Succeeded'
        iterations:
          type: integer
          title: Iterations
        objective:
          anyOf:
          - type: number
          - type: 'null'
          title: Objective
        constraint_violation:
          anyOf:
          - type: number
          - type: 'null'
          title: Constraint Violation
          description: max |c| over equality constraints and bounds
        wall_time_s:
          type: number
          title: Wall Time S
        setup_s:
          type: number
          title: Setup S
          description: time this job spent building its solver; ~0 when the engine had the solver of this
            structure built already
          default: 0.0
      type: object
      required:
      - name
      - status
      - return_status
      - iterations
      - wall_time_s
      title: SolverReport
      description: What the solver itself said. `status` comes from its return status.
    SpacetimeSpec:
      properties:
        kind:
          type: string
          const: spacetime
          title: Kind
        model:
          anyOf:
          - type: string
          - $ref: '#/components/schemas/Model'
          title: Model
          description: a built-in model's name, or a model given inline
        phases:
          items:
            $ref: '#/components/schemas/Phase'
          type: array
          maxItems: 32
          minItems: 1
          title: Phases
          description: the contact schedule, in order
        constraints:
          items:
            oneOf:
            - $ref: '#/components/schemas/PoseConstraint'
            - $ref: '#/components/schemas/PointConstraint'
            - $ref: '#/components/schemas/ComConstraint'
            - $ref: '#/components/schemas/JointLimits'
            - $ref: '#/components/schemas/VelocityLimits'
            - $ref: '#/components/schemas/TorqueLimits'
            - $ref: '#/components/schemas/GroundClearance'
            - $ref: '#/components/schemas/physanim__spacetime__constraints__Obstacle'
            - $ref: '#/components/schemas/Periodic'
            discriminator:
              propertyName: type
              mapping:
                com: '#/components/schemas/ComConstraint'
                ground_clearance: '#/components/schemas/GroundClearance'
                joint_limits: '#/components/schemas/JointLimits'
                obstacle: '#/components/schemas/physanim__spacetime__constraints__Obstacle'
                periodic: '#/components/schemas/Periodic'
                point: '#/components/schemas/PointConstraint'
                pose: '#/components/schemas/PoseConstraint'
                torque_limits: '#/components/schemas/TorqueLimits'
                velocity_limits: '#/components/schemas/VelocityLimits'
          type: array
          maxItems: 200
          title: Constraints
        objectives:
          items:
            $ref: '#/components/schemas/Objective'
          type: array
          maxItems: 16
          title: Objectives
        friction:
          anyOf:
          - type: number
            maximum: 10.0
            minimum: 0.0
          - type: 'null'
          title: Friction
          description: Coulomb coefficient of contacts
        mass_scales:
          additionalProperties:
            type: number
            maximum: 100.0
            exclusiveMinimum: 0.0
          type: object
          maxProperties: 64
          title: Mass Scales
          description: 'body -> factor on its mass and inertia, a value of the problem: a job with other
            factors re-solves the same structure, warm from `warm_start`'
        transcription:
          type: string
          enum:
          - finite_differences
          - hermite_simpson
          - bspline
          title: Transcription
          default: hermite_simpson
        control_points:
          anyOf:
          - type: integer
          - items:
              type: integer
            type: array
          - type: 'null'
          title: Control Points
          description: 'bspline: control points per coordinate, for every phase or one count per phase
            (at least 4; default a span per collocation interval, steps + 3)'
        refine:
          anyOf:
          - $ref: '#/components/schemas/RefineSpec'
          - type: 'null'
          description: 'bspline: hierarchical refinement, starting from `control_points` (default a span
            per four collocation intervals)'
        window:
          anyOf:
          - $ref: '#/components/schemas/WindowSpec'
          - type: 'null'
          description: re-solve only this window of the warm_start job
        solver:
          type: string
          enum:
          - ipopt
          - seed-sqp
          - fatrop
          title: Solver
          description: 'ipopt (MUMPS); seed-sqp (equality constraints only); fatrop: the problem laid
            out in stages and solved by a Riccati-based interior point, IPOPT solving it when fatrop fails
            (the result says so); hermite_simpson and finite_differences, no contact phases'
          default: ipopt
        max_iterations:
          type: integer
          maximum: 5000.0
          minimum: 1.0
          title: Max Iterations
          default: 500
        guess:
          anyOf:
          - $ref: '#/components/schemas/GuessSpec'
          - type: 'null'
        warm_start:
          anyOf:
          - type: string
            maxLength: 64
          - type: 'null'
          title: Warm Start
          description: id of an earlier job of this structure
      additionalProperties: false
      type: object
      required:
      - kind
      - model
      - phases
      title: SpacetimeSpec
      description: A spacetime-constraints problem and how to solve it.
      examples:
      - constraints:
        - at: start
          name: hanging
          q:
            hinge: 0.0
          type: pose
          v:
            hinge: 0.0
        - at: end
          name: up
          q:
            hinge: 3.14159
          type: pose
          v:
            hinge: 0.0
        kind: spacetime
        model: pendulum
        objectives:
        - type: torque_squared
        phases:
        - duration: 2.0
          name: swing
          steps: 60
    Spring:
      properties:
        name:
          type: string
          maxLength: 64
          minLength: 1
          pattern: ^[A-Za-z_][A-Za-z0-9_.-]*$
          title: Name
        a:
          type: string
          maxLength: 64
          minLength: 1
          pattern: ^[A-Za-z_][A-Za-z0-9_.-]*$
          title: A
          description: a node's name
        b:
          type: string
          maxLength: 64
          minLength: 1
          pattern: ^[A-Za-z_][A-Za-z0-9_.-]*$
          title: B
          description: a node's name
        stiffness:
          type: number
          maximum: 10000000.0
          exclusiveMinimum: 0.0
          title: Stiffness
          description: N/m
        damping:
          type: number
          maximum: 100000.0
          minimum: 0.0
          title: Damping
          description: along the axis (N s/m)
          default: 0.0
        rest_length:
          anyOf:
          - type: number
            maximum: 100.0
            exclusiveMinimum: 0.0
          - type: 'null'
          title: Rest Length
          description: 'm; default: the nodes'' distance at rest'
      additionalProperties: false
      type: object
      required:
      - name
      - a
      - b
      - stiffness
      title: Spring
    State:
      properties:
        name:
          type: string
          maxLength: 64
          minLength: 1
          pattern: ^[A-Za-z_][A-Za-z_0-9]*$
          title: Name
        laws:
          items:
            oneOf:
            - $ref: '#/components/schemas/PD'
            - $ref: '#/components/schemas/Attitude'
            - $ref: '#/components/schemas/Thrust'
            - $ref: '#/components/schemas/FootPlacement'
            - $ref: '#/components/schemas/BallPD'
            - $ref: '#/components/schemas/Attitude3D'
            - $ref: '#/components/schemas/FootPlacement3D'
            discriminator:
              propertyName: type
              mapping:
                attitude: '#/components/schemas/Attitude'
                attitude_3d: '#/components/schemas/Attitude3D'
                ball_pd: '#/components/schemas/BallPD'
                foot_placement: '#/components/schemas/FootPlacement'
                foot_placement_3d: '#/components/schemas/FootPlacement3D'
                pd: '#/components/schemas/PD'
                thrust: '#/components/schemas/Thrust'
          type: array
          maxItems: 64
          title: Laws
          description: joints without a law are limp
        transitions:
          items:
            $ref: '#/components/schemas/Transition'
          type: array
          maxItems: 32
          title: Transitions
          description: the first whose condition holds is taken
      additionalProperties: false
      type: object
      required:
      - name
      title: State
    SurfaceTrace:
      properties:
        nodes:
          items:
            type: string
          type: array
          title: Nodes
          description: node names, in the order `faces` index them
        faces:
          items:
            prefixItems:
            - type: integer
            - type: integer
            - type: integer
            type: array
            maxItems: 3
            minItems: 3
          type: array
          title: Faces
          description: triangles of the surface, counter-clockwise from outside
        muscles:
          items:
            prefixItems:
            - type: string
            - type: integer
            - type: integer
            type: array
            maxItems: 3
            minItems: 3
          type: array
          title: Muscles
          description: (muscle, node a, node b); its activation over time is the force series `muscle:<name>`
            (0 to 1)
      type: object
      required:
      - nodes
      - faces
      - muscles
      title: SurfaceTrace
      description: 'A deforming body (a mass-spring fish): its nodes are bodies of the Motion (`bodies[node]`),
        and this

        says how to draw the skin between them and which springs are muscles.'
    SwimController:
      properties:
        period:
          type: number
          maximum: 10.0
          exclusiveMinimum: 0.05
          title: Period
          description: s
        segments:
          additionalProperties:
            items:
              type: number
            type: array
          type: object
          title: Segments
          description: 'per segment, the left side''s activation as Fourier terms over a period: [c0,
            a1, b1, a2, b2, ...]'
        bias:
          additionalProperties:
            type: number
          type: object
          title: Bias
          description: per segment, added on the left and taken off the right (a positive bias turns left)
      additionalProperties: false
      type: object
      required:
      - period
      - segments
      title: SwimController
    Target:
      properties:
        x:
          type: number
          maximum: 1.5
          minimum: -1.5
          title: X
          description: where the base lands on the floor (m)
          default: 0.3
      additionalProperties: false
      type: object
      title: Target
    TaskKind:
      properties:
        kind:
          type: string
          title: Kind
        title:
          type: string
          title: Title
        description:
          type: string
          title: Description
        spec_schema:
          additionalProperties: true
          type: object
          title: Spec Schema
      type: object
      required:
      - kind
      - title
      - description
      - spec_schema
      title: TaskKind
    TaskTuning:
      properties:
        spec:
          additionalProperties: true
          type: object
          title: Spec
          description: a control_graph, tracking or san spec; its `kind` says which (default control_graph)
        parameters:
          items:
            $ref: '#/components/schemas/TunedNumber'
          type: array
          maxItems: 32
          minItems: 1
          title: Parameters
        objective:
          items:
            $ref: '#/components/schemas/ObjectiveTerm'
          type: array
          maxItems: 16
          minItems: 1
          title: Objective
          description: weighted terms, summed, minimized
      additionalProperties: false
      type: object
      required:
      - spec
      - parameters
      - objective
      title: TaskTuning
      description: 'A task to tune: its spec (as a job of that kind takes it; `kind` control_graph, tracking
        or san, default

        control_graph), the numbers to search and the objective over one run of the spec.'
    Thrust:
      properties:
        type:
          type: string
          const: thrust
          title: Type
        joint:
          type: string
          title: Joint
        force:
          anyOf:
          - type: number
          - type: string
          title: Force
          description: N (N m for a hinge)
      additionalProperties: false
      type: object
      required:
      - type
      - joint
      - force
      title: Thrust
      description: 'A force (or torque) straight at a joint: the hopper''s leg thrust.'
    TorqueLimits:
      properties:
        name:
          anyOf:
          - type: string
            maxLength: 80
          - type: 'null'
          title: Name
          description: name of the constraint in reports
        type:
          type: string
          const: torque_limits
          title: Type
        elastic:
          type: boolean
          title: Elastic
          description: rows with a penalized overshoot instead of hard bounds
          default: false
        limits:
          anyOf:
          - additionalProperties:
              prefixItems:
              - type: number
                maximum: 10000.0
                minimum: -10000.0
                title: lower
              - type: number
                maximum: 10000.0
                minimum: -10000.0
                title: upper
              type: array
              maxItems: 2
              minItems: 2
            type: object
          - type: 'null'
          title: Limits
          description: 'actuator -> [lower, upper] (N m or N); default: the model''s actuator limits'
        scale:
          type: number
          maximum: 1000.0
          exclusiveMinimum: 0.0
          title: Scale
          description: factor on every limit (dimensionless)
          default: 1.0
      additionalProperties: false
      type: object
      required:
      - type
      title: TorqueLimits
      description: 'Actuator controls within limits at every sample (bounds): the model''s, scaled, or
        these.'
    TrackingSpec:
      properties:
        kind:
          type: string
          const: tracking
          title: Kind
        objects:
          items:
            oneOf:
            - $ref: '#/components/schemas/Particle'
            - $ref: '#/components/schemas/Figure'
            discriminator:
              propertyName: type
              mapping:
                figure: '#/components/schemas/Figure'
                particle: '#/components/schemas/Particle'
          type: array
          maxItems: 32
          minItems: 1
          title: Objects
        coordination:
          items:
            oneOf:
            - $ref: '#/components/schemas/Formation'
            - $ref: '#/components/schemas/SeparationRule'
            - $ref: '#/components/schemas/Attach'
            discriminator:
              propertyName: type
              mapping:
                attach: '#/components/schemas/Attach'
                formation: '#/components/schemas/Formation'
                separation: '#/components/schemas/SeparationRule'
          type: array
          maxItems: 32
          title: Coordination
        gravity:
          type: number
          maximum: 100.0
          minimum: -100.0
          title: Gravity
          description: along y, for every object (m/s^2)
          default: -9.81
        duration:
          type: number
          exclusiveMinimum: 0.0
          title: Duration
          description: s
          default: 3.0
        dt:
          type: number
          maximum: 0.05
          minimum: 1.0e-05
          title: Dt
          description: simulation step (s)
          default: 0.001
        integrator:
          type: string
          enum:
          - rk4
          - euler
          title: Integrator
          default: rk4
      additionalProperties: false
      type: object
      required:
      - kind
      - objects
      title: TrackingSpec
      description: Objects follow invisible targets; the rules say how they keep together.
      examples:
      - duration: 3.0
        kind: tracking
        objects:
        - controller: computed_torque
          gains:
            kd: 40
            kp: 400
          joints:
            elbow:
              keyframes:
              - time: 0
                value:
                - 0
              - time: 1.5
                value:
                - -1.5
              - time: 3
                value:
                - 0
            shoulder:
              keyframes:
              - time: 0
                value:
                - 0
              - time: 1
                value:
                - 1.2
              - time: 3
                value:
                - -0.6
          model: double_pendulum
          name: arm
          type: figure
    Transition:
      properties:
        to:
          type: string
          title: To
        condition:
          type: string
          maxLength: 500
          minLength: 1
          title: Condition
          description: e.g. 'contact(foot)', 'time > 0.3', 'rate(leg) >= 0'
        set:
          additionalProperties:
            anyOf:
            - type: number
            - type: string
          type: object
          maxProperties: 16
          title: Set
          description: 'memories to set when this transition is taken, name -> value (e.g. {''stance_start'':
            ''t''})'
      additionalProperties: false
      type: object
      required:
      - to
      - condition
      title: Transition
    TransitionSpec:
      properties:
        kind:
          type: string
          const: transition
          title: Kind
        model:
          anyOf:
          - type: string
          - $ref: '#/components/schemas/Model'
          title: Model
          description: a built-in model's name, or a model given inline
        first:
          $ref: '#/components/schemas/FirstClip'
        second:
          $ref: '#/components/schemas/SecondClip'
        duration:
          anyOf:
          - type: number
            maximum: 20.0
            exclusiveMinimum: 0.0
          - type: 'null'
          title: Duration
          description: 's; none: free within the bounds'
        min_duration:
          anyOf:
          - type: number
            maximum: 20.0
            exclusiveMinimum: 0.0
          - type: 'null'
          title: Min Duration
          description: s, for a free duration
        max_duration:
          anyOf:
          - type: number
            maximum: 20.0
            exclusiveMinimum: 0.0
          - type: 'null'
          title: Max Duration
          description: s, for a free duration
        steps:
          type: integer
          maximum: 400.0
          minimum: 4.0
          title: Steps
          description: collocation intervals of the transition
          default: 30
        control_points:
          anyOf:
          - type: integer
            maximum: 403.0
            minimum: 4.0
          - type: 'null'
          title: Control Points
          description: per coordinate and contact phase; default a span per collocation interval
        max_iterations:
          type: integer
          maximum: 5000.0
          minimum: 1.0
          title: Max Iterations
          default: 500
      additionalProperties: false
      type: object
      required:
      - kind
      - model
      - first
      - second
      title: TransitionSpec
      description: A transition between two given motions, found by spacetime constraints.
      examples:
      - duration: 1.0
        first:
          coordinates:
            hinge:
            - 0
            - 0.2
            - 0.4
            - 0.6
            - 0.8
          leave: 1.0
          times:
          - 0
          - 0.5
          - 1
          - 1.5
          - 2
        kind: transition
        model: pendulum
        second:
          coordinates:
            hinge:
            - 2.0
            - 2.0
            - 2.0
            - 2.0
            - 2.0
          enter: 0.5
          times:
          - 0
          - 0.5
          - 1
          - 1.5
          - 2
    TuneSpec:
      properties:
        kind:
          type: string
          const: tune
          title: Kind
        creature:
          type: string
          const: swimmer
          title: Creature
          description: a creature of control/creatures.py
          default: swimmer
        controller:
          $ref: '#/components/schemas/OscillatorSpec'
          description: the gait to start from
        tune:
          items:
            $ref: '#/components/schemas/TunedParameter'
          type: array
          minItems: 1
          title: Tune
        objective:
          items:
            $ref: '#/components/schemas/ObjectiveTerm'
          type: array
          maxItems: 16
          minItems: 1
          title: Objective
          description: weighted terms, summed and minimized
        skill:
          anyOf:
          - $ref: '#/components/schemas/SkillGrid'
          - type: 'null'
          description: learn a skill table instead of one objective (by CMA-ES)
        task:
          anyOf:
          - $ref: '#/components/schemas/TaskTuning'
          - type: 'null'
          description: 'tune the numbers of another task''s controller instead of the creature''s gait:
            a control_graph or a tracking spec (CMA-ES; `cma` and `processes` apply, the gait fields not)'
        graph:
          anyOf:
          - $ref: '#/components/schemas/TaskTuning'
          - type: 'null'
          description: 'a control graph to tune: the same as `task` with a control_graph spec (kept for
            specs written before `task`)'
        fluid:
          $ref: '#/components/schemas/Fluid'
        duration:
          type: number
          maximum: 120.0
          exclusiveMinimum: 0.0
          title: Duration
          description: simulated time per rollout (s)
          default: 5.0
        dt:
          type: number
          maximum: 0.01
          minimum: 0.0001
          title: Dt
          description: simulation step (s)
          default: 0.001
        integrator:
          type: string
          enum:
          - rk4
          - euler
          title: Integrator
          default: rk4
        method:
          type: string
          enum:
          - cma
          - shooting
          title: Method
          description: 'cma: CMA-ES over compiled rollouts in a pool; shooting: IPOPT with gradients through
            the rollout (local)'
          default: cma
        cma:
          $ref: '#/components/schemas/CMASettings'
        iterations:
          type: integer
          maximum: 500.0
          minimum: 1.0
          title: Iterations
          description: 'shooting: IPOPT''s iteration limit'
          default: 20
        processes:
          anyOf:
          - type: integer
            maximum: 64.0
            minimum: 1.0
          - type: 'null'
          title: Processes
          description: 'rollout processes; default: the cores'
        warm_start:
          anyOf:
          - type: string
            maxLength: 64
          - type: 'null'
          title: Warm Start
          description: id of an earlier tune job to start from
      additionalProperties: false
      type: object
      required:
      - kind
      title: TuneSpec
      description: 'Tune a controller by CMA-ES over rollouts: a creature''s gait, or the named numbers
        of a control graph or a

        tracking scene (`task`).'
    TunedNumber:
      properties:
        name:
          type: string
          maxLength: 200
          minLength: 1
          title: Name
        lower:
          type: number
          maximum: 1000000.0
          minimum: -1000000.0
          title: Lower
        upper:
          type: number
          maximum: 1000000.0
          minimum: -1000000.0
          title: Upper
      additionalProperties: false
      type: object
      required:
      - name
      - lower
      - upper
      title: TunedNumber
      description: 'A number of the task to tune, by its name (a graph''s ''thrust'' or ''flight.hip.kp'';
        a tracking object''s

        ''arm.kp''; a network''s ''weight.hip_f.foot_b''), searched within [lower, upper].'
    TunedParameter:
      properties:
        name:
          type: string
          enum:
          - amplitude
          - frequency
          - phase
          - offset
          - kp
          - kd
          title: Name
          description: 'a parameter of the gait: amplitude, frequency, phase, offset (per joint), kp,
            kd (the servo''s)'
        lower:
          anyOf:
          - type: number
            maximum: 1000.0
            minimum: -1000.0
          - type: 'null'
          title: Lower
          description: 'search bound (its units); default: the creature''s'
        upper:
          anyOf:
          - type: number
            maximum: 1000.0
            minimum: -1000.0
          - type: 'null'
          title: Upper
          description: search bound (its units)
      additionalProperties: false
      type: object
      required:
      - name
      title: TunedParameter
    Turn:
      properties:
        command:
          type: string
          const: turn
          title: Command
        velocity:
          type: number
          maximum: 5.0
          exclusiveMinimum: 0.0
          title: Velocity
          description: m/s
        angle:
          type: number
          maximum: 50.0
          minimum: -50.0
          title: Angle
          description: heading change (rad), positive = to the left
        timeout:
          type: number
          maximum: 600.0
          exclusiveMinimum: 0.0
          title: Timeout
          description: give up after this long (s)
          default: 30.0
      additionalProperties: false
      type: object
      required:
      - command
      - velocity
      - angle
      title: Turn
    TurnEntry:
      properties:
        velocity:
          type: number
          title: Velocity
          description: m/s
        turn_rate:
          type: number
          title: Turn Rate
          description: rad/s, positive = to the left (counter-clockwise)
        controller:
          $ref: '#/components/schemas/OscillatorSpec'
      additionalProperties: false
      type: object
      required:
      - velocity
      - turn_rate
      - controller
      title: TurnEntry
    ValidationError:
      properties:
        loc:
          items:
            anyOf:
            - type: string
            - type: integer
          type: array
          title: Location
        msg:
          type: string
          title: Message
        type:
          type: string
          title: Error Type
        input:
          title: Input
        ctx:
          type: object
          title: Context
      type: object
      required:
      - loc
      - msg
      - type
      title: ValidationError
    ValidationErrorPublic:
      properties:
        message:
          type: string
          title: Message
          description: all problems, one sentence each
        detail:
          items:
            $ref: '#/components/schemas/FieldError'
          type: array
          title: Detail
      type: object
      required:
      - message
      - detail
      title: ValidationErrorPublic
    ValidityCheck:
      properties:
        figure:
          type: string
          title: Figure
          description: the key in `validity`
        label:
          type: string
          title: Label
          description: the figure's name in words, its unit suffix dropped
        value:
          anyOf:
          - type: number
          - type: 'null'
          title: Value
          description: 'null: not a number (a figure that could not be computed; it fails its limit)'
        unit:
          type: string
          title: Unit
          description: the value's unit in words ('' for a count or a pure number)
          default: ''
        limit:
          anyOf:
          - type: number
          - type: 'null'
          title: Limit
          description: 'None: the house has no limit for this figure'
        bad:
          anyOf:
          - type: string
            enum:
            - above
            - below
          - type: 'null'
          title: Bad
          description: which side of `limit` fails
        passed:
          anyOf:
          - type: boolean
          - type: 'null'
          title: Passed
          description: None when there is no limit to judge by
        meaning:
          type: string
          title: Meaning
          description: what failing means, in a sentence
          default: ''
        severity:
          anyOf:
          - type: string
            enum:
            - fail
            - warn
          - type: 'null'
          title: Severity
          description: 'with a limit: ''fail'' (the motion is not what it claims) or ''warn'' (expected
            in some settings; `meaning` says what to do)'
      type: object
      required:
      - figure
      - label
      - value
      title: ValidityCheck
      description: 'One validity figure judged by the house''s declared table (motion/checks.py): its
        unit and, for a

        figure the house knows how to judge, its limit, which side of it is bad, and whether it passed.'
    VelocityLimits:
      properties:
        name:
          anyOf:
          - type: string
            maxLength: 80
          - type: 'null'
          title: Name
          description: name of the constraint in reports
        type:
          type: string
          const: velocity_limits
          title: Type
        limits:
          additionalProperties:
            type: number
            maximum: 10000.0
            exclusiveMinimum: 0.0
          type: object
          title: Limits
          description: velocity name -> max speed
          x-coordinates: v
      additionalProperties: false
      type: object
      required:
      - type
      - limits
      title: VelocityLimits
      description: '|v| at most these speeds at every node (a motor''s top speed): velocity name -> limit
        (rad/s or m/s).'
    ViolatedConstraint:
      properties:
        name:
          type: string
          title: Name
        time:
          anyOf:
          - type: number
          - type: 'null'
          title: Time
          description: s; None for a constraint not tied to a time
        size:
          type: number
          title: Size
          description: amount of violation, in the constraint's units
      type: object
      required:
      - name
      - size
      title: ViolatedConstraint
      description: A constraint that the returned iterate does not satisfy.
    WindowSpec:
      properties:
        t0:
          type: number
          maximum: 10000.0
          minimum: 0.0
          title: T0
          description: s, the window's start
        t1:
          type: number
          maximum: 10000.0
          minimum: 0.0
          title: T1
          description: s, the window's end (after t0)
      additionalProperties: false
      type: object
      required:
      - t0
      - t1
      title: WindowSpec
      description: 'A spacetime window (Cohen 1992): re-solve only the motion between t0 and t1 of the
        `warm_start` job.'
    physanim__control__creatures__Servo:
      properties:
        kp:
          type: number
          maximum: 10000.0
          minimum: 0.0
          title: Kp
          description: joint servo stiffness (N m/rad)
          default: 1.0
        kd:
          type: number
          maximum: 1000.0
          minimum: 0.0
          title: Kd
          description: joint servo damping (N m s/rad)
          default: 0.05
      additionalProperties: false
      type: object
      title: Servo
    physanim__control__fish__behaviour__Obstacle:
      properties:
        centre:
          prefixItems:
          - type: number
            title: x
          - type: number
            title: y
          - type: number
            title: z
          type: array
          maxItems: 3
          minItems: 3
          title: Centre
          description: m
        radius:
          type: number
          maximum: 100.0
          exclusiveMinimum: 0.0
          title: Radius
          description: m
      additionalProperties: false
      type: object
      required:
      - centre
      - radius
      title: Obstacle
    physanim__control__fish__behaviour__Seek:
      properties:
        mode:
          type: string
          const: seek
          title: Mode
          default: seek
        target:
          prefixItems:
          - type: number
            title: x
          - type: number
            title: y
          - type: number
            title: z
          type: array
          maxItems: 3
          minItems: 3
          title: Target
          description: the point to reach (m); only its x and z are steered for
        speed:
          anyOf:
          - type: number
            maximum: 10.0
            exclusiveMinimum: 0.0
          - type: 'null'
          title: Speed
          description: 'cruising speed (m/s); default: the fastest learned'
        reach:
          type: number
          maximum: 100.0
          exclusiveMinimum: 0.0
          title: Reach
          description: reached within this distance (m)
          default: 0.5
        obstacles:
          items:
            $ref: '#/components/schemas/physanim__control__fish__behaviour__Obstacle'
          type: array
          maxItems: 64
          title: Obstacles
      additionalProperties: false
      type: object
      required:
      - target
      title: Seek
    physanim__control__graph__obstacles__Obstacle:
      properties:
        x:
          type: number
          maximum: 100.0
          minimum: -100.0
          title: X
          description: the box's centre on the floor (m)
        width:
          type: number
          maximum: 2.0
          exclusiveMinimum: 0.0
          title: Width
          description: its extent along x (m)
          default: 0.2
        height:
          type: number
          maximum: 1.0
          exclusiveMinimum: 0.0
          title: Height
          description: its height (m)
      additionalProperties: false
      type: object
      required:
      - x
      - height
      title: Obstacle
      description: 'A box on the floor, across the creature''s plane: nothing of it may enter the box.'
    physanim__control__san__creature__Servo:
      properties:
        joint:
          type: string
          title: Joint
          description: an actuated 1-DOF joint of the model
        'off':
          type: number
          maximum: 6.3
          minimum: -6.3
          title: 'Off'
          description: target angle while the node is 0 (rad)
        'on':
          type: number
          maximum: 6.3
          minimum: -6.3
          title: 'On'
          description: target angle while the node is 1 (rad)
        kp:
          type: number
          maximum: 100000.0
          exclusiveMinimum: 0.0
          title: Kp
          description: stiffness (N m/rad)
        kd:
          type: number
          maximum: 10000.0
          minimum: 0.0
          title: Kd
          description: damping (N m s/rad)
      additionalProperties: false
      type: object
      required:
      - joint
      - 'off'
      - 'on'
      - kp
      - kd
      title: Servo
      description: 'The PD servo an actuator node drives: target `off` (node 0) or `on` (node 1).'
    physanim__control__supervisor__Seek:
      properties:
        target:
          prefixItems:
          - type: number
            title: x
          - type: number
            title: y
          type: array
          maxItems: 2
          minItems: 2
          title: Target
          description: point in the x-y plane to swim to (m)
        velocity:
          type: number
          maximum: 5.0
          exclusiveMinimum: 0.0
          title: Velocity
          description: m/s
          default: 0.15
        turn_when:
          type: number
          maximum: 3.2
          exclusiveMinimum: 0.0
          title: Turn When
          description: turn while the bearing is off by more (rad)
          default: 0.35
        arrive_radius:
          type: number
          maximum: 10.0
          exclusiveMinimum: 0.0
          title: Arrive Radius
          description: arrived within this distance (m)
          default: 0.15
      additionalProperties: false
      type: object
      required:
      - target
      title: Seek
    physanim__spacetime__constraints__Obstacle:
      properties:
        name:
          anyOf:
          - type: string
            maxLength: 80
          - type: 'null'
          title: Name
          description: name of the constraint in reports
        type:
          type: string
          const: obstacle
          title: Type
        x_min:
          type: number
          maximum: 10000.0
          minimum: -10000.0
          title: X Min
          description: near edge (m)
        x_max:
          type: number
          maximum: 10000.0
          minimum: -10000.0
          title: X Max
          description: far edge (m)
        height:
          type: number
          maximum: 100.0
          minimum: 0.0
          title: Height
          description: height of the box (m)
        points:
          anyOf:
          - items:
              type: string
            type: array
          - type: 'null'
          title: Points
          description: 'contact point names; default: all of the model''s'
        bodies:
          items:
            $ref: '#/components/schemas/BodyPoint'
          type: array
          maxItems: 64
          title: Bodies
          description: more points, fixed in bodies
        smoothing:
          type: number
          maximum: 1.0
          exclusiveMinimum: 0.0
          title: Smoothing
          description: width of the logistic edges (m)
          default: 0.005
      additionalProperties: false
      type: object
      required:
      - type
      - x_min
      - x_max
      - height
      title: Obstacle
      description: 'A box on the floor from x_min to x_max, `height` tall, that these points pass over.


        Smooth: each point stays above height * s(x), with s a product of two logistic steps of

        width `smoothing`, about 1 over the box and 0 away from it.'
  securitySchemes:
    HTTPBearer:
      type: http
      description: an API key (physanim keys create --owner NAME)
      scheme: bearer
    APIKeyHeader:
      type: apiKey
      description: the same key, in a header of its own
      in: header
      name: X-API-Key
