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
  /api/jobs:
    post:
      tags:
      - jobs
      summary: Create Job
      description: Queue a task; its spec's `kind` says which.
      operationId: jobs-create
      requestBody:
        required: true
        content:
          application/json:
            schema:
              $ref: '#/components/schemas/ParticleSpec'
      responses:
        '202':
          description: Successful Response
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/JobPublic'
        '422':
          description: the spec is invalid
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ValidationErrorPublic'
    get:
      tags:
      - jobs
      summary: List Jobs
      description: Jobs, newest first.
      operationId: jobs-list
      parameters:
      - name: offset
        in: query
        required: false
        schema:
          type: integer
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
          description: no such job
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
          description: no such job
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
  /api/jobs/{job_id}/result:
    get:
      tags:
      - jobs
      summary: Job Result
      description: 'The Motion of a finished job (also of an infeasible one: its last iterate).'
      operationId: jobs-result
      parameters:
      - name: job_id
        in: path
        required: true
        schema:
          type: string
          title: Job Id
      responses:
        '200':
          description: the Motion
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Motion'
        '404':
          description: no such job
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
      description: 'Server-sent events: one `progress` per solver iteration, then `status` with the final
        job.'
      operationId: jobs-events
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
          description: '`progress` events, then one `status` event'
          content:
            application/json:
              schema: {}
            text/event-stream: {}
        '404':
          description: no such job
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
        '422':
          description: Validation Error
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/HTTPValidationError'
components:
  schemas:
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
    ErrorPublic:
      properties:
        detail:
          type: string
          title: Detail
      type: object
      required:
      - detail
      title: ErrorPublic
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
          - type: number
          - type: number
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
          - type: number
          - type: number
          - type: number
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
          const: ok
          title: Status
        version:
          type: string
          title: Version
        engine:
          type: string
          title: Engine
        running_jobs:
          type: integer
          title: Running Jobs
      type: object
      required:
      - status
      - version
      - engine
      - running_jobs
      title: HealthPublic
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
            type: number
          type: object
          title: Validity
          description: physical-consistency figures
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
        solver_state:
          anyOf:
          - additionalProperties: true
            type: object
          - type: 'null'
          title: Solver State
          description: what a later solve of the same structure warm-starts from (primal and dual values,
            and a key naming the structure)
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
      type: object
      required:
      - name
      - status
      - return_status
      - iterations
      - wall_time_s
      title: SolverReport
      description: What the solver itself said. `status` comes from its return status.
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
