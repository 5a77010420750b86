openapi: 3.1.0
info:
  title: MitralSPH simulation service
  version: 0.1.0
  summary: Submit 2D SPH heart-valve simulations, watch them run, fetch frames and HDF5 results.
  description: |
    Jobs are long-running operations: a job resource with a `status`, a `progress` and, when it
    stops, an `error` or a result file. Every error body is `application/problem+json`
    (RFC 9457) with our `errors: [{pointer, rule, message}]` for validation problems.
    All quantities are SI. The scene format is `scene.schema.json`; the result file layout is
    `hdf5-layout.md`.
servers:
  - url: http://127.0.0.1:8080
# Every route but /healthz needs a bearer token when the server runs with --auth required
# (see components.securitySchemes); with --auth off (loopback only) none is checked.
security:
  - bearerAuth: []
tags:
  - name: jobs
  - name: results
  - name: scene
  - name: studies
  - name: system
paths:
  /v1/jobs:
    post:
      tags: [jobs]
      operationId: submitJob
      summary: Submit a job (the scene is validated and its memory estimated before it is queued)
      parameters:
        - name: Idempotency-Key
          in: header
          required: false
          description: |
            A retried submit with the same key and the same body returns the same job
            (header `Idempotent-Replayed: true`); the same key with another body is 422.
          schema: {type: string, minLength: 1, maxLength: 255}
      requestBody:
        required: true
        content:
          application/json:
            schema: {$ref: '#/components/schemas/JobRequest'}
            examples:
              default_scene: {value: {scene: {}}}
              short_channel:
                value:
                  scene: {bodies: [], time: {end: 0.05}}
                  priority: 1
                  tags: [demo]
                  limits: {wall_time_s: 600}
      responses:
        '201':
          description: Queued (or, with a known Idempotency-Key, the job first created with it)
          headers:
            Location: {schema: {type: string}, description: '/v1/jobs/{id}'}
            ETag: {$ref: '#/components/headers/ETag'}
          content:
            application/json:
              schema: {$ref: '#/components/schemas/Job'}
        '400': {$ref: '#/components/responses/BadRequest'}
        '401': {$ref: '#/components/responses/Unauthorized'}
        '403': {$ref: '#/components/responses/Forbidden'}
        '413': {$ref: '#/components/responses/TooLarge'}
        '415': {$ref: '#/components/responses/BadRequest'}
        '422': {$ref: '#/components/responses/Unprocessable'}
        '429': {$ref: '#/components/responses/QuotaExceeded'}
        '503': {$ref: '#/components/responses/Unavailable'}
    get:
      tags: [jobs]
      operationId: listJobs
      summary: List jobs, newest first, paginated
      parameters:
        - {name: status, in: query, schema: {$ref: '#/components/schemas/JobStatus'}}
        - {name: tag, in: query, schema: {type: string}}
        - name: page_size
          in: query
          description: default 20, at most 100
          schema: {type: integer, minimum: 1, maximum: 100}
        - name: page_token
          in: query
          description: the `next_page_token` of the previous page (opaque)
          schema: {type: string}
      responses:
        '200':
          description: One page
          content:
            application/json:
              schema: {$ref: '#/components/schemas/JobPage'}
        '400': {$ref: '#/components/responses/BadRequest'}
  /v1/jobs/{id}:
    parameters:
      - $ref: '#/components/parameters/JobId'
    get:
      tags: [jobs]
      operationId: getJob
      summary: The job resource (poll with If-None-Match for 304)
      parameters:
        - {name: If-None-Match, in: header, schema: {type: string}}
      responses:
        '200':
          description: The job
          headers:
            ETag: {$ref: '#/components/headers/ETag'}
          content:
            application/json:
              schema: {$ref: '#/components/schemas/Job'}
        '304': {description: Not modified since the ETag given}
        '404': {$ref: '#/components/responses/NotFound'}
    delete:
      tags: [jobs]
      operationId: deleteJob
      summary: Remove a finished job (succeeded, failed or cancelled) and its files
      responses:
        '204': {description: Removed}
        '404': {$ref: '#/components/responses/NotFound'}
        '409': {$ref: '#/components/responses/Conflict'}
  /v1/jobs/{id}/scene:
    parameters:
      - $ref: '#/components/parameters/JobId'
    get:
      tags: [jobs]
      operationId: getJobScene
      summary: The job's scene as it runs (defaults filled in)
      responses:
        '200':
          description: The filled-in scene
          content:
            application/json:
              schema: {$ref: './scene.schema.json'}
        '404': {$ref: '#/components/responses/NotFound'}
  /v1/jobs/{id}/cancel:
    parameters:
      - $ref: '#/components/parameters/JobId'
    post:
      tags: [jobs]
      operationId: cancelJob
      summary: Cancel a queued or running job (a running one stops within about a second)
      responses:
        '200':
          description: |
            The job: `cancelled` when it was queued; a running job stays `running` until its
            worker has stopped, then turns `cancelled`.
          content:
            application/json:
              schema: {$ref: '#/components/schemas/Job'}
        '404': {$ref: '#/components/responses/NotFound'}
        '409': {$ref: '#/components/responses/Conflict'}
  /v1/jobs/{id}/events:
    parameters:
      - $ref: '#/components/parameters/JobId'
    get:
      tags: [jobs]
      operationId: jobEvents
      summary: Server-Sent Events of the job, from the start or after Last-Event-ID
      description: |
        Events: `progress` (data: ProgressEvent), `snapshot` (data: SnapshotEvent) each time a
        frame is written, `status` (data: StatusEvent) at every status change. The stream ends
        after the `status` event of a final status (succeeded, failed, cancelled). Event ids are
        persisted: reconnect with `Last-Event-ID` to get what was missed. While nothing
        happens a comment line `: heartbeat` is sent every 15 s.
      parameters:
        - {name: Last-Event-ID, in: header, schema: {type: string, pattern: '^[0-9]+$'}}
        - {name: last_event_id, in: query, description: same as the header, for clients that cannot set headers, schema: {type: integer, minimum: 0}}
      responses:
        '429':
          description: The server has its maximum of open event streams (Retry-After)
          content:
            application/problem+json:
              schema: {$ref: '#/components/schemas/Problem'}
        '200':
          description: |
            The event stream: SSE by default; with `Accept: application/x-ndjson`, one JSON
            object a line, `{"id", "event", "data"}`, and `{"event": "heartbeat"}` while idle.
          content:
            text/event-stream:
              schema: {type: string}
            application/x-ndjson:
              schema: {type: string}
        '404': {$ref: '#/components/responses/NotFound'}
  /v1/jobs/{id}/snapshots:
    parameters:
      - $ref: '#/components/parameters/JobId'
    get:
      tags: [results]
      operationId: listSnapshots
      summary: The frames written so far
      responses:
        '200':
          description: Frames in order
          content:
            application/json:
              schema: {$ref: '#/components/schemas/SnapshotList'}
        '404': {$ref: '#/components/responses/NotFound'}
  /v1/jobs/{id}/snapshots/{frame}:
    parameters:
      - $ref: '#/components/parameters/JobId'
      - name: frame
        in: path
        required: true
        description: index of /snapshots/NNNNNN in the result file, from 0
        schema: {type: integer, minimum: 0}
    get:
      tags: [results]
      operationId: getSnapshot
      summary: One frame as JSON
      parameters:
        - name: fields
          in: query
          description: comma-separated subset of position,velocity,pressure,density,kind,id,stress (default all but stress)
          schema: {type: string}
          example: position,velocity,kind
        - name: stride
          in: query
          description: keep only the particles whose id is a multiple of k
          schema: {type: integer, minimum: 1, default: 1}
      responses:
        '200':
          description: The frame
          content:
            application/json:
              schema: {$ref: '#/components/schemas/Frame'}
        '400': {$ref: '#/components/responses/BadRequest'}
        '404': {$ref: '#/components/responses/NotFound'}
  /v1/jobs/{id}/result:
    parameters:
      - $ref: '#/components/parameters/JobId'
    get:
      tags: [results]
      operationId: getResult
      summary: The run's HDF5 file (layout in hdf5-layout.md), once the job has stopped
      parameters:
        - {name: Range, in: header, description: 'one range, bytes=a-b, bytes=a- or bytes=-n', schema: {type: string}}
        - {name: If-Range, in: header, description: an ETag of this file, schema: {type: string}}
      responses:
        '200':
          description: The whole file (Content-Disposition names it ID.h5)
          headers:
            ETag: {$ref: '#/components/headers/ETag'}
            Accept-Ranges: {schema: {type: string, const: bytes}}
            Content-Disposition: {schema: {type: string}}
          content:
            application/x-hdf5:
              schema: {type: string, contentMediaType: application/x-hdf5}
        '206':
          description: The requested range
          headers:
            Content-Range: {schema: {type: string}}
            ETag: {$ref: '#/components/headers/ETag'}
          content:
            application/x-hdf5:
              schema: {type: string, contentMediaType: application/x-hdf5}
        '404': {$ref: '#/components/responses/NotFound'}
        '409': {$ref: '#/components/responses/Conflict'}
        '416': {$ref: '#/components/responses/RangeNotSatisfiable'}
  /v1/jobs/{id}/result.xmf:
    parameters:
      - $ref: '#/components/parameters/JobId'
    get:
      tags: [results]
      operationId: getResultXdmf
      summary: The XDMF sidecar for ParaView; it refers to the HDF5 file as ID.h5
      responses:
        '200':
          description: XDMF (XML)
          content:
            application/xml:
              schema: {type: string}
        '404': {$ref: '#/components/responses/NotFound'}
        '409': {$ref: '#/components/responses/Conflict'}
  /v1/studies:
    post:
      tags: [studies]
      operationId: createStudy
      summary: Create a parameter study (every variant is validated before any job is queued)
      description: |
        `sweep` runs the grid of every combination (the first pointer varies slowest);
        `variants` runs the listed assignments. Pointers (RFC 6901) address the scene with
        defaults filled in (`GET /v1/scene/defaults`), so `/bodies/0/material/shear_modulus`
        works with `base: {}`; a pointer the filled scene lacks is refused. Each variant becomes
        an ordinary job tagged `study:ID` (plus `tags`), with `priority` and `limits`. A
        variant that is not a runnable job is a 422 whose `errors` point at the value that made
        it so (`/sweep/~1fluid~1viscosity/2`, `/variants/3/~1fluid~1viscosity`) or into `/base`,
        and carries `variant` (its index) and `values`; nothing is queued then.
      parameters:
        - name: Idempotency-Key
          in: header
          required: false
          description: |
            A retried creation with the same key and body returns the same study (header
            `Idempotent-Replayed: true`) and queues nothing; the same key with another body is 422.
          schema: {type: string, minLength: 1, maxLength: 255}
      requestBody:
        required: true
        content:
          application/json:
            schema: {$ref: '#/components/schemas/StudyRequest'}
            examples:
              shear_modulus:
                value:
                  base: {time: {end: 0.25}, resolution: {dx: 0.001}}
                  sweep: {/bodies/0/material/shear_modulus: [120000, 380000, 1200000]}
              grid:
                value:
                  base: {bodies: [], resolution: {dx: 0.002}, time: {end: 0.02}}
                  sweep:
                    /domain/left/velocity/amplitude: [0.05, 0.1]
                    /fluid/viscosity: [0.002, 0.004]
      responses:
        '201':
          description: Created (or, with a known Idempotency-Key, the study first created with it)
          headers:
            Location: {schema: {type: string}, description: '/v1/studies/{id}'}
          content:
            application/json:
              schema: {$ref: '#/components/schemas/Study'}
        '400': {$ref: '#/components/responses/BadRequest'}
        '413': {$ref: '#/components/responses/TooLarge'}
        '415': {$ref: '#/components/responses/BadRequest'}
        '422': {$ref: '#/components/responses/Unprocessable'}
        '503': {$ref: '#/components/responses/Unavailable'}
  /v1/studies/{id}:
    parameters:
      - $ref: '#/components/parameters/StudyId'
    get:
      tags: [studies]
      operationId: getStudy
      summary: The study with every job's status and, for jobs that succeeded, summary numbers
      description: |
        Summary numbers are computed from a job's HDF5 result on the first read after it
        succeeded and stored with the study (a finished result never changes, and the workers
        stay free of study bookkeeping).
      responses:
        '200':
          description: The study
          content:
            application/json:
              schema: {$ref: '#/components/schemas/Study'}
        '404': {$ref: '#/components/responses/NotFound'}
    delete:
      tags: [studies]
      operationId: deleteStudy
      summary: Remove the study and its jobs (with their files)
      responses:
        '204': {description: Removed}
        '404': {$ref: '#/components/responses/NotFound'}
        '409':
          description: Some of its jobs have not stopped (`unfinished_jobs`); cancel the study first
          content:
            application/problem+json:
              schema: {$ref: '#/components/schemas/Problem'}
  /v1/studies/{id}/table.csv:
    parameters:
      - $ref: '#/components/parameters/StudyId'
    get:
      tags: [studies]
      operationId: getStudyTable
      summary: The study as CSV, one row per job
      description: |
        Columns: `id`, `status`, one per swept pointer (its value as JSON), `wall_s`, then for
        each body `NAME.max_tip_displacement`, `NAME.max_opening_angle_deg`, `NAME.peak_force`,
        and `peak_pressure_drop`. An empty cell is a number not known (the job has not
        succeeded, or the result cannot give it; see StudySummary). RFC 4180, CRLF line ends.
      responses:
        '200':
          description: The table
          content:
            text/csv:
              schema: {type: string}
        '404': {$ref: '#/components/responses/NotFound'}
  /v1/studies/{id}/cancel:
    parameters:
      - $ref: '#/components/parameters/StudyId'
    post:
      tags: [studies]
      operationId: cancelStudy
      summary: Cancel every job of the study that has not stopped
      responses:
        '200':
          description: The study (running jobs turn `cancelled` once their workers stop)
          content:
            application/json:
              schema: {$ref: '#/components/schemas/Study'}
        '404': {$ref: '#/components/responses/NotFound'}
  /v1/scene/defaults:
    get:
      tags: [scene]
      operationId: sceneDefaults
      summary: The default scene (the paper's test case); a submitted scene is a merge patch on it
      responses:
        '200':
          description: The default scene
          content:
            application/json:
              schema: {$ref: './scene.schema.json'}
  /v1/scene/check:
    post:
      tags: [scene]
      operationId: checkScene
      summary: Validate a scene and return it filled in, with its particle count and memory estimate
      requestBody:
        required: true
        content:
          application/json:
            schema: {$ref: './scene.schema.json'}
      responses:
        '200':
          description: Valid
          content:
            application/json:
              schema: {$ref: '#/components/schemas/SceneCheck'}
        '400': {$ref: '#/components/responses/BadRequest'}
        '413': {$ref: '#/components/responses/TooLarge'}
        '422': {$ref: '#/components/responses/Unprocessable'}
  /healthz:
    get:
      tags: [system]
      operationId: health
      security: []
      responses:
        '200':
          description: Serving
          content:
            application/json:
              schema: {$ref: '#/components/schemas/Health'}
        '503': {$ref: '#/components/responses/Unavailable'}
  /metrics:
    get:
      tags: [system]
      operationId: metrics
      summary: Prometheus text format (an admin token when auth is required)
      responses:
        '200':
          description: Metrics
          content:
            text/plain:
              schema: {type: string}
        '401': {$ref: '#/components/responses/Unauthorized'}
        '403': {$ref: '#/components/responses/Forbidden'}
components:
  securitySchemes:
    bearerAuth:
      type: http
      scheme: bearer
      description: |
        `Authorization: Bearer msph_<id>_<secret>`, a token printed once by
        `mitralsph-server token create --data DIR --name NAME --role read|submit|admin
        [--tenant T]` (the store keeps only a salted hash; `token list` and `token revoke`
        manage them, and a revocation holds from the next request). Roles: `read` may GET
        (and check scenes), `submit` may also submit, cancel and delete its tenant's jobs and
        studies, `admin` may do everything, `/metrics` included. Every job and study belongs
        to the tenant of the token that created it: another tenant gets 404 for it and sees
        only its own in listings. Any route may answer 401 (no token, an unknown or revoked
        one; with `WWW-Authenticate: Bearer`) or 403 (the role is too low).
  parameters:
    JobId:
      name: id
      in: path
      required: true
      schema: {type: string, pattern: '^[0-9a-f]{16}$'}
    StudyId:
      name: id
      in: path
      required: true
      schema: {type: string, pattern: '^[0-9a-f]{16}$'}
  headers:
    ETag:
      description: changes whenever the resource changes
      schema: {type: string}
  responses:
    BadRequest:
      description: Malformed request (bad JSON, a bad query parameter)
      content:
        application/problem+json:
          schema: {$ref: '#/components/schemas/Problem'}
    Unprocessable:
      description: Well-formed but refused (scene breaks the schema or physics, memory estimate over the cap, Idempotency-Key reused with another body)
      content:
        application/problem+json:
          schema: {$ref: '#/components/schemas/Problem'}
    NotFound:
      description: No such job, frame or route
      content:
        application/problem+json:
          schema: {$ref: '#/components/schemas/Problem'}
    Conflict:
      description: The job's status does not allow this now
      content:
        application/problem+json:
          schema: {$ref: '#/components/schemas/Problem'}
    TooLarge:
      description: The request body is larger than the server's limit
      content:
        application/problem+json:
          schema: {$ref: '#/components/schemas/Problem'}
    RangeNotSatisfiable:
      description: The Range lies outside the file (Content-Range gives its size)
      content:
        application/problem+json:
          schema: {$ref: '#/components/schemas/Problem'}
    Unauthorized:
      description: No bearer token, or one that is unknown or revoked
      headers:
        WWW-Authenticate: {schema: {type: string}}
      content:
        application/problem+json:
          schema: {$ref: '#/components/schemas/Problem'}
    Forbidden:
      description: The token's role does not allow this route (`role`, `required_role`)
      content:
        application/problem+json:
          schema: {$ref: '#/components/schemas/Problem'}
    QuotaExceeded:
      description: |
        A tenant quota is used up: `quota` names it (`active_jobs`: queued plus running jobs;
        `particle_steps_per_day`: the scenes' estimated particle-steps submitted this UTC day),
        with `limit` and `used`; retry after Retry-After seconds.
      headers:
        Retry-After: {schema: {type: integer}}
      content:
        application/problem+json:
          schema: {$ref: '#/components/schemas/Problem'}
    Unavailable:
      description: Shutting down or overloaded; retry after Retry-After seconds
      headers:
        Retry-After: {schema: {type: integer}}
      content:
        application/problem+json:
          schema: {$ref: '#/components/schemas/Problem'}
  schemas:
    JobStatus:
      type: string
      enum: [queued, running, succeeded, failed, cancelled]
    JobRequest:
      type: object
      additionalProperties: false
      required: [scene]
      properties:
        scene:
          description: a merge patch on the default scene (`{}` is the default scene)
          $ref: './scene.schema.json'
        priority:
          type: integer
          minimum: -1000
          maximum: 1000
          default: 0
          description: higher runs first; equal priorities run in submission order
        tags:
          type: array
          maxItems: 32
          items: {type: string, minLength: 1, maxLength: 64}
        limits: {$ref: '#/components/schemas/JobLimits'}
    JobLimits:
      type: object
      additionalProperties: false
      properties:
        wall_time_s:
          type: number
          exclusiveMinimum: 0
          description: the job is stopped and failed past this much run time
        memory_mb:
          type: number
          exclusiveMinimum: 0
          description: refuse the job when its memory estimate exceeds this (the server's own cap applies too)
    Job:
      type: object
      required: [id, status, progress, sim_time, step, steps_per_s, eta_s, priority, tags, created_at, started_at, finished_at, error]
      properties:
        id: {type: string}
        status: {$ref: '#/components/schemas/JobStatus'}
        progress: {type: number, minimum: 0, maximum: 1}
        sim_time: {type: number, description: simulated time reached, s}
        end_time: {type: number, description: the scene's time.end, s}
        step: {type: integer, minimum: 0}
        steps_per_s: {type: number, minimum: 0}
        eta_s: {type: [number, 'null'], description: estimated seconds to the end, null when unknown}
        priority: {type: integer}
        tags: {type: array, items: {type: string}}
        limits: {$ref: '#/components/schemas/JobLimits'}
        particles: {type: integer, description: particles at t = 0 (estimate)}
        memory_estimate_mb: {type: number}
        frames: {type: integer, description: frames written so far}
        attempts: {type: integer, description: times a worker has started (or resumed) the job}
        created_at: {type: string, format: date-time}
        started_at: {type: [string, 'null'], format: date-time}
        finished_at: {type: [string, 'null'], format: date-time}
        error:
          description: why the job failed; for an unstable run `diagnosis` holds the solver's diagnosis
          oneOf:
            - type: 'null'
            - $ref: '#/components/schemas/Problem'
        links:
          type: object
          additionalProperties: {type: string}
    JobPage:
      type: object
      required: [jobs, next_page_token]
      properties:
        jobs: {type: array, items: {$ref: '#/components/schemas/Job'}}
        next_page_token: {type: string, description: empty on the last page}
    SnapshotList:
      type: object
      required: [job, frames]
      properties:
        job: {type: string}
        frames:
          type: array
          items: {$ref: '#/components/schemas/SnapshotInfo'}
    SnapshotInfo:
      type: object
      required: [index, time, step]
      properties:
        index: {type: integer, minimum: 0}
        time: {type: number}
        step: {type: integer}
        url: {type: string}
    Vec2List:
      type: array
      items: {type: array, items: {type: number}, minItems: 2, maxItems: 2}
    Frame:
      type: object
      required: [frame, time, step, count]
      properties:
        frame: {type: integer}
        time: {type: number}
        step: {type: integer}
        count: {type: integer, description: particles in this answer (after stride)}
        stride: {type: integer}
        units: {type: object, additionalProperties: {type: string}}
        position: {$ref: '#/components/schemas/Vec2List'}
        velocity: {$ref: '#/components/schemas/Vec2List'}
        pressure: {type: array, items: {type: number}}
        density: {type: array, items: {type: number}}
        kind: {type: array, items: {type: integer}}
        id: {type: array, items: {type: integer}}
        stress:
          description: deviatoric stress (Sxx, Sxy, Syy, Szz) per particle, empty for fluid-only runs
          type: array
          items: {type: array, items: {type: number}, minItems: 4, maxItems: 4}
    ProgressEvent:
      type: object
      required: [progress, sim_time, step, steps_per_s, eta_s]
      properties:
        progress: {type: number}
        sim_time: {type: number}
        step: {type: integer}
        steps_per_s: {type: number}
        eta_s: {type: [number, 'null']}
    SnapshotEvent:
      type: object
      required: [frame, time, step]
      properties:
        frame: {type: integer}
        time: {type: number}
        step: {type: integer}
    StatusEvent:
      type: object
      required: [status, error]
      properties:
        status: {$ref: '#/components/schemas/JobStatus'}
        error:
          oneOf:
            - type: 'null'
            - $ref: '#/components/schemas/Problem'
    SceneCheck:
      type: object
      required: [scene, particles, memory_bytes, fits]
      properties:
        scene: {$ref: './scene.schema.json'}
        particles: {type: integer}
        fluid_particles: {type: integer}
        memory_bytes: {type: number}
        memory_mb: {type: number}
        max_job_memory_mb: {type: number}
        fits: {type: boolean, description: the estimate is within the server's memory cap}
        h: {type: number, description: smoothing length, m}
        dt_estimate: {type: number, description: first time step, s}
        steps_estimate: {type: integer}
    Health:
      type: object
      required: [status]
      properties:
        status: {type: string, enum: [ok, draining]}
        queued: {type: integer}
        running: {type: integer}
    StudyRequest:
      type: object
      additionalProperties: false
      required: [base]
      oneOf:
        - required: [sweep]
        - required: [variants]
      properties:
        base:
          type: object
          description: the scene every variant starts from (a merge patch on the default scene)
        sweep:
          type: object
          description: JSON pointer into the scene -> the values it takes (at most 256 combinations)
          minProperties: 1
          additionalProperties: {type: array, minItems: 1}
        variants:
          type: array
          minItems: 1
          maxItems: 256
          items:
            type: object
            minProperties: 1
            description: JSON pointer -> value
        priority: {type: integer, minimum: -1000, maximum: 1000}
        tags:
          type: array
          maxItems: 31
          items: {type: string, minLength: 1, maxLength: 64}
        limits: {$ref: '#/components/schemas/JobLimits'}
    Study:
      type: object
      required: [id, created_at, status, parameters, variants, counts, request, jobs, links]
      properties:
        id: {type: string}
        created_at: {type: string, format: date-time}
        status:
          type: string
          enum: [active, finished]
          description: finished once every job has stopped (succeeded, failed, cancelled or deleted)
        parameters:
          type: array
          items: {type: string}
          description: the swept JSON pointers, in the table's column order
        variants: {type: integer, description: how many jobs the study creates}
        counts:
          type: object
          description: 'jobs per status (deleted: removed on their own)'
          additionalProperties: {type: integer}
        request: {type: object, description: the body the study was created from}
        jobs:
          type: array
          items: {$ref: '#/components/schemas/StudyJob'}
        links:
          type: object
          properties:
            self: {type: string}
            table: {type: string}
            cancel: {type: string}
    StudyJob:
      type: object
      required: [id, position, status, values, progress, wall_s, error, summary, links]
      properties:
        id: {type: string}
        position: {type: integer, description: the variant's index (row-major in a sweep)}
        status:
          type: string
          enum: [queued, running, succeeded, failed, cancelled, deleted]
        values: {type: object, description: JSON pointer -> this job's value}
        progress: {type: [number, 'null']}
        wall_s: {type: [number, 'null'], description: run time so far, s}
        error: {description: the job's problem object when it failed}
        summary:
          oneOf:
            - {$ref: '#/components/schemas/StudySummary'}
            - {type: 'null'}
        links:
          type: object
          properties:
            job: {type: string}
    StudySummary:
      type: object
      description: |
        Computed from the job's result file. null where the file cannot give a number:
        `peak_force` without a `/bodies/NAME/force` series; tip numbers of a body without a
        clamp; `peak_pressure_drop` unless the scene lists two point probes (`probes` entries
        with `type: point`) whose `/probes/NAME/pressure` series the file holds with at least
        one finite sample (a probe with no fluid near it reads NaN).
      required: [bodies, peak_pressure_drop, wall_s]
      properties:
        wall_s: {type: number, description: the job's run time, s}
        peak_pressure_drop:
          type: [number, 'null']
          description: max over samples of |p1(t) - p2(t)| between the first two point probes, Pa
        bodies:
          type: object
          description: body name -> its numbers
          additionalProperties:
            type: object
            required: [kind, peak_force]
            properties:
              kind: {type: string, enum: [elastic, wall]}
              peak_force:
                type: [number, 'null']
                description: max over samples of |F(t)|, the fluid's force per unit depth, N/m
              max_tip_displacement:
                type: [number, 'null']
                description: |
                  elastic bodies: max over time of |tip(t) - tip(0)|, m. The tip is
                  `/bodies/NAME/tip` when the file has it, else the particle farthest from the
                  clamp at t = 0, matched by id through the snapshots.
              max_opening_angle_deg:
                type: [number, 'null']
                description: |
                  elastic bodies: max over time of the angle between the chord from the clamp
                  (the centroid of the body's particles inside the clamp at t = 0) to tip(t) and
                  the same chord at t = 0, degrees.
    Problem:
      type: object
      description: RFC 9457 problem details
      required: [type, title, status]
      properties:
        type: {type: string, description: 'urn:mitralsph:problem:SLUG'}
        title: {type: string}
        status: {type: integer}
        detail: {type: string}
        instance: {type: string}
        errors:
          type: array
          items:
            type: object
            required: [message]
            properties:
              pointer: {type: string, description: RFC 6901 pointer into the request body}
              parameter: {type: string, description: the query parameter or header at fault}
              rule: {type: string}
              message: {type: string}
        diagnosis: {type: object, description: the solver's diagnosis of an unstable run}
        step: {type: integer}
        time: {type: number}
