openapi: 3.1.0
info:
  title: Jampacker
  version: 0.1.0
  summary: Bin packing for robot arms, as an asynchronous job service.
  description: |
    Post an order (a bin and the items to pack); a worker packs it in the background and the job's
    result is a plan: which unit goes where, in which orientation, in which order a robot can place
    it from above. `docs/http-contract.md` is the source of truth; this document describes it.

    Every error is an RFC 9457 `application/problem+json` document (`Problem`). Every response
    carries `X-Request-Id`. A known path called with another method answers `405` with `Allow`;
    any other path answers `404`.

    HTTP (RFC 9110/9112): `HEAD` is answered wherever `GET` is, with the same headers
    (`Content-Length` of the `GET` body) and no body. A method HTTP does not define answers `501`
    (`not-implemented`); an HTTP/1.1 request without exactly one `Host` header, or with a
    malformed percent-escape in its path, `400`. Request targets may be absolute
    (`http://host:port/path`); path segments are percent-decoded before matching (`%2F` stays
    inside its segment). A request whose header or body does not arrive within
    `--header-timeout-ms` / `--read-timeout-ms` answers `408` (`request-timeout`) and the
    connection closes; an idle connection that sent nothing is just closed. Connections beyond
    `--max-connections`, or `--max-connections-per-client` from one address, are answered `503`
    (`too-many-connections`) with `Retry-After` and closed, before any request is read.

    Limits: every size is finite, > 0 and <= 1e6 (in the order's units); at most 200000 units
    (sum of quantities) and 10000 item lines per order; JSON nesting depth <= 32; request bodies
    <= 8 MiB (`--max-body-bytes`). Unknown fields in an order are ignored.

    Sessions (`/v1/sessions`, a live cell): at most `--max-sessions` (64) open at once (`503`
    `sessions-full` beyond, no expiry: delete sessions when done); a session's catalogue at most
    200 lines with unique skus and 10000 units (its arrivals); its body at most 1 MiB, an
    arrival's or a bin close's at most 16 KiB; an arrival's `lookahead` at most 10 skus.

    API keys and tenants (README "Keys and tenants"): off by default, when every route is open
    (and the server listens on 127.0.0.1). With `serve --require-keys` every `/v1` route needs
    `Authorization: Bearer <key>` (keys from `jampacker keys create`): without a known, active
    key it answers `401` (`unauthorized`, `WWW-Authenticate: Bearer`). What a key creates (jobs,
    executions, sessions, cells with their offsets) is its own: another key of scope `orders`
    gets `404`, worded as for an id that does not exist, and listings show only its own; a key of
    scope `admin` sees everything and is the only one for `/metrics` (`403` otherwise).
    Idempotency-Keys are per API key. Each key may make `--rate-limit-rps` (50) requests a second
    with bursts of `--rate-limit-burst` (100); beyond, `429` (`rate-limited`) with `Retry-After`.
    `/healthz`, `/readyz` and `/openapi.yaml` stay open. Bounds: a presented key at most 128
    bytes; a key name 1 to 64 of `[A-Za-z0-9._-]`; at most 1000 active keys.
  contact:
    name: Jampacker maintainers
    url: https://jampacker.invalid/
  license:
    name: MIT
    identifier: MIT
servers:
  - url: http://127.0.0.1:8080
    description: A local `jampacker serve` (default host and port)
# Without --require-keys no key is needed (the empty requirement); with it, a Bearer key.
security:
  - {}
  - apiKey: []
tags:
  - name: orders
    description: Submitting orders to pack.
  - name: jobs
    description: Following, listing, canceling and deleting packing jobs.
  - name: sessions
    description: A live packing cell's sessions, one arrival at a time (quasi-online planner).
  - name: executor
    description: Robot cells and the executions of plans on them (trajectories, FRM, live cells).
  - name: operations
    description: Health, readiness, metrics and this document.
  - name: viewer
    description: The browser 3D viewer of plans and robot trajectories.

paths:
  /v1/orders:
    post:
      tags: [orders]
      operationId: createOrder
      summary: Submit an order
      description: |
        Validates the order and queues a packing job, durably, before answering `202` with the
        job and its `Location`. With `Prefer: wait=N` the answer is held until the job finishes
        (then `200` with the plan in `result`) or N seconds pass (then the usual `202`).
        With `Idempotency-Key`, the same key and a byte-identical body return the original job
        (`Idempotency-Replayed: true`); the same key with another body is rejected.
        Send an `Idempotency-Key` with every POST: a client whose request timed out or lost its
        connection cannot know whether the job was committed, and a retry with the same key and
        body is then safe (it returns that job, also after a server restart, never a second one).

        The body is the JSON order (`application/json`) or a VMAC palletizing competition
        order.xml (`application/xml` or `text/xml`: Message/PalletInit and Message/Order, mm and
        grams, one Barcode per box). An order.xml is converted here to the JSON order document
        (a pallet bin, upright articles, kg; each article's VMAC fields and barcodes kept on its
        item line), and that document is what is validated, stored, planned, digested for
        `Idempotency-Key` and shown in the job; its plan is also available as a pack list
        (`GET /v1/jobs/{id}/packlist.xml`). Limits and `Prefer: wait` are the same for both.
      parameters:
        - $ref: '#/components/parameters/IdempotencyKey'
        - $ref: '#/components/parameters/Prefer'
        - $ref: '#/components/parameters/RequestId'
      requestBody:
        required: true
        content:
          application/json:
            schema:
              $ref: '#/components/schemas/Order'
            examples:
              small:
                $ref: '#/components/examples/SmallOrder'
          application/xml:
            schema:
              $ref: '#/components/schemas/VmacOrderXml'
          text/xml:
            schema:
              $ref: '#/components/schemas/VmacOrderXml'
      responses:
        '200':
          description: |
            The job finished within `Prefer: wait=N`, or an idempotent replay of a finished job.
          headers:
            Location:
              $ref: '#/components/headers/Location'
            Preference-Applied:
              $ref: '#/components/headers/PreferenceApplied'
            Idempotency-Replayed:
              $ref: '#/components/headers/IdempotencyReplayed'
            X-Request-Id:
              $ref: '#/components/headers/RequestId'
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Job'
              examples:
                succeeded:
                  $ref: '#/components/examples/SucceededJob'
        '202':
          description: 'The job is queued (or still running after `Prefer: wait=N`).'
          headers:
            Location:
              $ref: '#/components/headers/Location'
            Retry-After:
              $ref: '#/components/headers/RetryAfter'
            Idempotency-Replayed:
              $ref: '#/components/headers/IdempotencyReplayed'
            X-Request-Id:
              $ref: '#/components/headers/RequestId'
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Job'
              examples:
                queued:
                  $ref: '#/components/examples/QueuedJob'
        '400':
          description: >-
            The body is not JSON (`malformed-json`), an XML body is not well-formed XML
            (`malformed-xml`), or a header is bad (`bad-request`).
          headers:
            X-Request-Id:
              $ref: '#/components/headers/RequestId'
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
              examples:
                malformed:
                  $ref: '#/components/examples/MalformedJsonProblem'
                malformedXml:
                  $ref: '#/components/examples/MalformedXmlProblem'
        '408':
          $ref: '#/components/responses/RequestTimeout'
        '413':
          $ref: '#/components/responses/BodyTooLarge'
        '415':
          $ref: '#/components/responses/UnsupportedMediaType'
        '422':
          description: |
            The order is invalid (`validation`, with `errors`: JSON pointers, or for an order.xml
            the element's path, e.g. `/Message/Order/OrderLines/OrderLine[3]/Article/Length`;
            `/callback_url` when it is malformed, does not resolve, or reaches a private or
            loopback address without `--allow-private-callbacks`), or the Idempotency-Key was
            already used with another body (`idempotency-key-reuse`).
          headers:
            X-Request-Id:
              $ref: '#/components/headers/RequestId'
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
              examples:
                validation:
                  $ref: '#/components/examples/ValidationProblem'
                idempotencyKeyReuse:
                  $ref: '#/components/examples/IdempotencyKeyReuseProblem'
        '503':
          $ref: '#/components/responses/QueueFull'
        '401':
          $ref: '#/components/responses/Unauthorized'
        '429':
          $ref: '#/components/responses/RateLimited'

  /v1/jobs:
    get:
      tags: [jobs]
      operationId: listJobs
      summary: List jobs
      description: Jobs newest first, without their results, one page at a time.
      parameters:
        - name: status
          in: query
          description: Only jobs in this state.
          required: false
          schema:
            $ref: '#/components/schemas/JobStatus'
        - name: limit
          in: query
          description: Page size.
          required: false
          schema:
            type: integer
            minimum: 1
            maximum: 100
            default: 20
        - name: page_token
          in: query
          description: |
            The `next_page_token` of the previous page (opaque). Each query parameter may be
            given at most once, and not empty (`400` otherwise).
          required: false
          schema:
            type: string
            minLength: 1
        - $ref: '#/components/parameters/RequestId'
      responses:
        '200':
          description: One page of jobs.
          headers:
            X-Request-Id:
              $ref: '#/components/headers/RequestId'
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/JobPage'
              examples:
                page:
                  $ref: '#/components/examples/JobPage'
        '400':
          description: A bad `status`, `limit` or `page_token`; `errors[].pointer` is `/query/<name>`.
          headers:
            X-Request-Id:
              $ref: '#/components/headers/RequestId'
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
              examples:
                badLimit:
                  $ref: '#/components/examples/BadLimitProblem'
        '401':
          $ref: '#/components/responses/Unauthorized'
        '429':
          $ref: '#/components/responses/RateLimited'

  /v1/jobs/{id}:
    parameters:
      - $ref: '#/components/parameters/JobId'
    get:
      tags: [jobs]
      operationId: getJob
      summary: Get a job
      description: |
        The job, with the plan in `result` once it has succeeded. `ETag` changes with every change
        of the job; sending it back in `If-None-Match` answers `304` while nothing changed.
      parameters:
        - name: If-None-Match
          in: header
          description: An `ETag` from an earlier answer.
          required: false
          schema:
            type: string
            examples: ['"j0123456789abcdef0123456789abcdef.3"']
        - $ref: '#/components/parameters/RequestId'
      responses:
        '200':
          description: The job.
          headers:
            ETag:
              $ref: '#/components/headers/ETag'
            Retry-After:
              $ref: '#/components/headers/RetryAfterUnfinished'
            X-Request-Id:
              $ref: '#/components/headers/RequestId'
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Job'
              examples:
                succeeded:
                  $ref: '#/components/examples/SucceededJob'
                queued:
                  $ref: '#/components/examples/QueuedJob'
        '304':
          description: The job has not changed since the `ETag` sent in `If-None-Match`.
          headers:
            ETag:
              $ref: '#/components/headers/ETag'
            X-Request-Id:
              $ref: '#/components/headers/RequestId'
        '404':
          $ref: '#/components/responses/NotFound'
        '401':
          $ref: '#/components/responses/Unauthorized'
        '429':
          $ref: '#/components/responses/RateLimited'
    head:
      tags: [jobs]
      operationId: headJob
      summary: A job's headers
      description: |
        `GET` without the body (as for every `GET` route): whether the job exists, and its
        `ETag` (with `If-None-Match`, `304` while nothing changed).
      parameters:
        - $ref: '#/components/parameters/RequestId'
      responses:
        '200':
          description: The job exists; `Content-Length` is that of the `GET` body.
          headers:
            ETag:
              $ref: '#/components/headers/ETag'
            Retry-After:
              $ref: '#/components/headers/RetryAfterUnfinished'
            X-Request-Id:
              $ref: '#/components/headers/RequestId'
        '304':
          description: The job has not changed since the `ETag` sent in `If-None-Match`.
          headers:
            ETag:
              $ref: '#/components/headers/ETag'
            X-Request-Id:
              $ref: '#/components/headers/RequestId'
        '404':
          description: No such job (no body).
          headers:
            X-Request-Id:
              $ref: '#/components/headers/RequestId'
        '401':
          $ref: '#/components/responses/Unauthorized'
        '429':
          $ref: '#/components/responses/RateLimited'
    delete:
      tags: [jobs]
      operationId: deleteJob
      summary: Delete a finished job
      description: Removes a succeeded, failed or canceled job.
      parameters:
        - $ref: '#/components/parameters/RequestId'
      responses:
        '204':
          description: Deleted.
          headers:
            X-Request-Id:
              $ref: '#/components/headers/RequestId'
        '404':
          $ref: '#/components/responses/NotFound'
        '409':
          description: The job is queued or running (`not-deletable`); cancel it first.
          headers:
            X-Request-Id:
              $ref: '#/components/headers/RequestId'
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
              examples:
                notDeletable:
                  $ref: '#/components/examples/NotDeletableProblem'
        '401':
          $ref: '#/components/responses/Unauthorized'
        '429':
          $ref: '#/components/responses/RateLimited'

  /v1/jobs/{id}/cancel:
    parameters:
      - $ref: '#/components/parameters/JobId'
    post:
      tags: [jobs]
      operationId: cancelJob
      summary: Cancel a job
      description: |
        A queued job is canceled at once (`200`). A running job is asked to stop (`202`); its
        worker stops at its next progress tick and the job then ends `canceled`.
      parameters:
        - $ref: '#/components/parameters/RequestId'
      responses:
        '200':
          description: The job was queued and is now canceled.
          headers:
            X-Request-Id:
              $ref: '#/components/headers/RequestId'
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Job'
              examples:
                canceled:
                  $ref: '#/components/examples/CanceledJob'
        '202':
          description: The job is running; cancellation was requested.
          headers:
            X-Request-Id:
              $ref: '#/components/headers/RequestId'
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Job'
              examples:
                running:
                  $ref: '#/components/examples/RunningJob'
        '404':
          $ref: '#/components/responses/NotFound'
        '409':
          description: The job has already finished (`not-cancelable`).
          headers:
            X-Request-Id:
              $ref: '#/components/headers/RequestId'
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
              examples:
                notCancelable:
                  $ref: '#/components/examples/NotCancelableProblem'
        '401':
          $ref: '#/components/responses/Unauthorized'
        '429':
          $ref: '#/components/responses/RateLimited'

  /v1/jobs/{id}/events:
    parameters:
      - $ref: '#/components/parameters/JobId'
    get:
      tags: [jobs]
      operationId: streamJobEvents
      summary: Follow a job (Server-Sent Events)
      description: |
        The job's append-only event log: one event per change of the job, `id: <seq>` (1, 2, 3, ...
        per job, without gaps, kept across server restarts), `event: status`,
        `data: <JobSummary>`; while the planner searches, `event: best` with
        `data: {"bins": 3, "placed": 40, "utilization": 0.8123}` for each better plan found (at
        most one per worker heartbeat); later versions add other event types (trajectory
        segments; `callback`, one per attempt to deliver the order's `callback_url`, after the
        job finished: `data: {"attempt": 1, "status": 500, "delivered": false,
        "next_retry_at": "..."}`, with `"status": null` and an `error` when there was no
        answer, and `next_retry_at` null after the last attempt), which clients should ignore
        if unknown. Progress-only events stop after the
        1000th event of a job; state changes are always sent. Without `Last-Event-ID` the stream
        starts with the latest event (the job's current state); with `Last-Event-ID: n` it
        resumes right after event n (`0`: from the first event), so a reconnecting client misses
        nothing and sees nothing twice, even across a restart. A `: keepalive` comment is sent
        after `--sse-heartbeat-ms` without an event. The stream closes after the event of a
        finished job (at once if the job is finished and n is its last event); for a finished
        job a fresh reader starts at the event that finished it, followed by the callback
        attempts recorded so far.
      parameters:
        - name: Last-Event-ID
          in: header
          description: The seq (`id:`) of the last event the client has seen.
          required: false
          schema:
            type: string
            pattern: '^[0-9]+$'
            examples: ['3']
        - $ref: '#/components/parameters/RequestId'
      responses:
        '200':
          description: An event stream.
          headers:
            X-Request-Id:
              $ref: '#/components/headers/RequestId'
          content:
            text/event-stream:
              schema:
                type: string
                description: SSE events whose `data` is a `JobSummary` as one line of JSON.
              examples:
                stream:
                  summary: The first and the last event of a job (read with Last-Event-ID 0)
                  value: |
                    id: 1
                    event: status
                    data: {"id":"j0123456789abcdef0123456789abcdef","kind":"pack","status":"queued","order_id":"PO-1","progress":{"placed":0,"total":3},"attempts":0,"created_at":"2026-12-14T04:10:27.123Z","started_at":null,"finished_at":null}

                    id: 4
                    event: status
                    data: {"id":"j0123456789abcdef0123456789abcdef","kind":"pack","status":"succeeded","order_id":"PO-1","progress":{"placed":3,"total":3},"attempts":1,"created_at":"2026-12-14T04:10:27.123Z","started_at":"2026-12-14T04:10:27.130Z","finished_at":"2026-12-14T04:10:27.134Z"}

        '404':
          $ref: '#/components/responses/NotFound'
        '401':
          $ref: '#/components/responses/Unauthorized'
        '429':
          $ref: '#/components/responses/RateLimited'

  /v1/jobs/{id}/packlist.xml:
    parameters:
      - $ref: '#/components/parameters/JobId'
    get:
      tags: [jobs]
      operationId: getJobPackList
      summary: Get a succeeded job's plan as a VMAC pack list
      description: |
        The plan in the VMAC competition's packlist.xml format: Response/PackList with one
        PackPallet per bin of the plan, each with its Packages (PackSequence consecutive from 1
        per pallet, the Article, the Barcode, PlacePosition = the centre of the box's top face,
        the Orientation code; integers, mm). Any order has one: the items of a JSON order, which
        carry no VMAC fields, are listed under their sku with generated barcodes. Only a
        succeeded pack job has a plan (`409` otherwise).
      parameters:
        - $ref: '#/components/parameters/RequestId'
      responses:
        '200':
          description: The pack list.
          headers:
            ETag:
              $ref: '#/components/headers/ETag'
            X-Request-Id:
              $ref: '#/components/headers/RequestId'
          content:
            application/xml:
              schema:
                $ref: '#/components/schemas/VmacPackListXml'
        '404':
          $ref: '#/components/responses/NotFound'
        '409':
          description: The job is queued, running, failed or canceled (`no-plan`).
          headers:
            X-Request-Id:
              $ref: '#/components/headers/RequestId'
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
              examples:
                noPlan:
                  $ref: '#/components/examples/NoPlanProblem'
        '401':
          $ref: '#/components/responses/Unauthorized'
        '429':
          $ref: '#/components/responses/RateLimited'

  /v1/jobs/{id}/bins/{k}.png:
    parameters:
      - $ref: '#/components/parameters/JobId'
      - $ref: '#/components/parameters/BinIndex'
    get:
      tags: [jobs]
      operationId: getBinPng
      summary: Get a picture of one bin of a succeeded job's plan (PNG)
      description: |
        An isometric view of bin `k` (the plan's `bins[k]`, from 0) from the front right and
        above: every placement a box with three shaded faces and outlines, coloured by SKU (a
        stable hash of the sku: the same SKU has the same colour in every picture), drawn in a
        painter's order that is exact for disjoint boxes; the bin's outline, a title line (order
        id, bin, "N of M placements") and a legend of up to 12 SKUs (none below 240 px). Drawn
        with OpenCV, anti-aliased, encoded by `cv::imencode`. `?step=N` draws only the first `N`
        placements in `sequence` order, in the same frame as the whole bin, so that the steps of
        a bin line up. The width is `?width=` (64..4096 px, default 800); the height follows the
        view (at most 4096 px: a tall bin is scaled down). At most 200000 placements are drawn
        (`422` `too-large` beyond; no order allowed by default has more). Only a succeeded pack
        job has pictures (`409` `no-plan` otherwise, as for the pack list). A picture of
        2·10⁵ placements takes seconds (docs/benchmarks.md "Pictures").
      parameters:
        - $ref: '#/components/parameters/PictureStep'
        - $ref: '#/components/parameters/PictureWidth'
        - $ref: '#/components/parameters/RequestId'
      responses:
        '200':
          description: The picture.
          headers:
            ETag:
              $ref: '#/components/headers/PictureETag'
            X-Request-Id:
              $ref: '#/components/headers/RequestId'
          content:
            image/png:
              schema:
                type: string
                contentMediaType: image/png
        '304':
          description: '`If-None-Match` names this picture''s ETag.'
        '400':
          $ref: '#/components/responses/BadPicture'
        '404':
          $ref: '#/components/responses/NotFound'
        '409':
          $ref: '#/components/responses/NoPlan'
        '422':
          $ref: '#/components/responses/PictureTooLarge'
        '503':
          $ref: '#/components/responses/PicturesBusy'
        '401':
          $ref: '#/components/responses/Unauthorized'
        '429':
          $ref: '#/components/responses/RateLimited'

  /v1/jobs/{id}/bins/{k}.svg:
    parameters:
      - $ref: '#/components/parameters/JobId'
      - $ref: '#/components/parameters/BinIndex'
    get:
      tags: [jobs]
      operationId: getBinSvg
      summary: Get a picture of one bin of a succeeded job's plan (SVG)
      description: |
        The same picture as `GET /v1/jobs/{id}/bins/{k}.png`, as SVG text: the title, the
        bin's floor and far edges, then one `<g class="box" data-sku data-unit data-sequence>`
        per box drawn (its faces and outline) in painter's order, then the bin's near edges and
        the legend. Same parameters, bounds and answers.
      parameters:
        - $ref: '#/components/parameters/PictureStep'
        - $ref: '#/components/parameters/PictureWidth'
        - $ref: '#/components/parameters/RequestId'
      responses:
        '200':
          description: The picture.
          headers:
            ETag:
              $ref: '#/components/headers/PictureETag'
            X-Request-Id:
              $ref: '#/components/headers/RequestId'
          content:
            image/svg+xml:
              schema:
                type: string
        '304':
          description: '`If-None-Match` names this picture''s ETag.'
        '400':
          $ref: '#/components/responses/BadPicture'
        '404':
          $ref: '#/components/responses/NotFound'
        '409':
          $ref: '#/components/responses/NoPlan'
        '422':
          $ref: '#/components/responses/PictureTooLarge'
        '503':
          $ref: '#/components/responses/PicturesBusy'
        '401':
          $ref: '#/components/responses/Unauthorized'
        '429':
          $ref: '#/components/responses/RateLimited'

  /v1/sessions:
    post:
      tags: [sessions]
      operationId: createSession
      summary: Open a live-cell session
      description: |
        A robot cell does not choose the arrival order: it opens a session with the bin and the
        catalogue of items that may arrive, then posts each arrival (`POST
        /v1/sessions/{id}/arrivals`) and is told where to put it. The body is the order contract
        of `POST /v1/orders` (`Order`: bin, items, options incl. stability; every rule and bound
        is shared), except: `planner` must be absent or `quasi-online` (sessions always decide
        with the quasi-online policy); an omitted `quantity` means 1, as in an order; the
        quantities bound the arrivals (at most 10000 in all, `max_session_units`) over at most 200
        lines, and skus must be unique; `options.simulate` and `bin.cog_window` are refused (a
        placed unit cannot be taken back). An item that fits no allowed orientation in an empty
        bin (or is heavier than `max_weight`, or cannot stand alone there at the order's
        stability level) is refused here, naming `/items/i/size` (or `/items/i/weight`), so that
        every arrival of a created session can be placed in an empty bin. Body at most 1 MiB.
        The session is durable (in the job database) before the `201`. At most `--max-sessions`
        (default 64) sessions are open at once: beyond that `503` `sessions-full` with
        `Retry-After`; a session closed (its last unit placed, or `end_session`) or deleted frees
        its place. Sessions do not expire: delete them when done.
      parameters:
        - $ref: '#/components/parameters/RequestId'
      requestBody:
        required: true
        content:
          application/json:
            schema:
              $ref: '#/components/schemas/Order'
            examples:
              tote:
                $ref: '#/components/examples/SessionCatalogue'
      responses:
        '201':
          description: The session, open, with an empty plan.
          headers:
            Location:
              $ref: '#/components/headers/SessionLocation'
            X-Request-Id:
              $ref: '#/components/headers/RequestId'
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Session'
        '400':
          description: The body is not JSON (`malformed-json`).
          headers:
            X-Request-Id:
              $ref: '#/components/headers/RequestId'
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '413':
          $ref: '#/components/responses/BodyTooLarge'
        '415':
          $ref: '#/components/responses/UnsupportedMediaType'
        '422':
          description: >-
            The catalogue is invalid (`validation`, `errors` by JSON pointer), including an item
            that fits no allowed orientation in an empty bin (`/items/i/size`).
          headers:
            X-Request-Id:
              $ref: '#/components/headers/RequestId'
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '503':
          description: '`--max-sessions` sessions are open (`sessions-full`).'
          headers:
            Retry-After:
              $ref: '#/components/headers/RetryAfter'
            X-Request-Id:
              $ref: '#/components/headers/RequestId'
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '401':
          $ref: '#/components/responses/Unauthorized'
        '429':
          $ref: '#/components/responses/RateLimited'

  /v1/sessions/{id}:
    parameters:
      - $ref: '#/components/parameters/SessionId'
    get:
      tags: [sessions]
      operationId: getSession
      summary: Get a session
      description: |
        The session's state, the arrivals left per sku, the decision figures and the plan so far
        in the plan document's form (`SessionPlan`): every placed unit in its bin, in arrival
        order (the `sequence` the cell placed them in), and the units still to come as
        `unpacked` (`not arrived yet`), so that `jampacker check CATALOGUE PLAN` accepts it at any
        stage. Read from the store: after a restart it is the same document.
      parameters:
        - $ref: '#/components/parameters/RequestId'
      responses:
        '200':
          description: The session.
          headers:
            X-Request-Id:
              $ref: '#/components/headers/RequestId'
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Session'
        '404':
          $ref: '#/components/responses/NotFound'
        '401':
          $ref: '#/components/responses/Unauthorized'
        '429':
          $ref: '#/components/responses/RateLimited'
    delete:
      tags: [sessions]
      operationId: deleteSession
      summary: Delete a session
      description: Removes the session (open or closed) and its decisions; waits for an arrival in flight.
      parameters:
        - $ref: '#/components/parameters/RequestId'
      responses:
        '204':
          description: Deleted.
          headers:
            X-Request-Id:
              $ref: '#/components/headers/RequestId'
        '404':
          $ref: '#/components/responses/NotFound'
        '401':
          $ref: '#/components/responses/Unauthorized'
        '429':
          $ref: '#/components/responses/RateLimited'

  /v1/sessions/{id}/arrivals:
    parameters:
      - $ref: '#/components/parameters/SessionId'
    post:
      tags: [sessions]
      operationId: postArrival
      summary: A unit arrives; where does it go?
      description: |
        The quasi-online planner decides where the arriving unit goes in the open bin (opening
        the next bin when none is open), within the decision budget (100 ms by default), off the
        HTTP I/O threads; the placement is committed to the store before the answer. Arrivals to
        one session are serialised. `placement: null` with a `reason`: the open bin has no room
        for this unit; nothing was placed or used up: close the bin (`POST
        /v1/sessions/{id}/bins/close`) and post the arrival again. The session closes by itself
        once every unit of the catalogue has been placed.

        Retries are safe: with an `Idempotency-Key` already answered, or an `arrival` index
        below the session's next one, the committed answer comes back (`200`,
        `Idempotency-Replayed: true`) and nothing is placed; a replay whose sku, index or key
        disagrees with the committed arrival is `409` `arrival-mismatch`, and so is an `arrival`
        index beyond the next one. Also after a restart: the session is rebuilt by replaying its
        committed placements, never by deciding again.
      parameters:
        - name: Idempotency-Key
          in: header
          description: 1..255 printable ASCII characters naming this unit's arrival.
          required: false
          schema:
            type: string
            minLength: 1
            maxLength: 255
            pattern: '^[\x20-\x7E]+$'
        - $ref: '#/components/parameters/RequestId'
      requestBody:
        required: true
        content:
          application/json:
            schema:
              $ref: '#/components/schemas/Arrival'
      responses:
        '200':
          description: Where the unit goes, or `placement null` (close the bin).
          headers:
            Idempotency-Replayed:
              $ref: '#/components/headers/IdempotencyReplayed'
            X-Request-Id:
              $ref: '#/components/headers/RequestId'
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ArrivalResult'
        '400':
          description: The body is not JSON (`malformed-json`) or the Idempotency-Key is bad (`bad-request`).
          headers:
            X-Request-Id:
              $ref: '#/components/headers/RequestId'
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '404':
          $ref: '#/components/responses/NotFound'
        '409':
          description: >-
            The session is closed (`session-closed`); every unit of this sku has arrived
            (`catalogue-exhausted`, pointer `/sku`); a retry that disagrees with the committed
            arrival, or an `arrival` index ahead of the session (`arrival-mismatch`, naming
            `/sku`, `/arrival` or `/headers/Idempotency-Key`); another server appended first
            (`conflict`: retry).
          headers:
            X-Request-Id:
              $ref: '#/components/headers/RequestId'
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '413':
          $ref: '#/components/responses/BodyTooLarge'
        '415':
          $ref: '#/components/responses/UnsupportedMediaType'
        '422':
          description: >-
            `validation`: an unknown sku (`/sku`), a bad or unknown field, a `lookahead` longer
            than 10 (`/lookahead`) or naming an unknown sku or more units than are left to arrive
            (`/lookahead/i`).
          headers:
            X-Request-Id:
              $ref: '#/components/headers/RequestId'
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '401':
          $ref: '#/components/responses/Unauthorized'
        '429':
          $ref: '#/components/responses/RateLimited'

  /v1/sessions/{id}/bins/close:
    parameters:
      - $ref: '#/components/parameters/SessionId'
    post:
      tags: [sessions]
      operationId: closeSessionBin
      summary: Close the open bin
      description: |
        The open bin takes no more units (the cell sends it away); the next arrival opens a new
        one. With `{"end_session": true}` the session also closes (no more arrivals; it frees
        its place under `--max-sessions`), with or without an open bin. The body may be empty.
      parameters:
        - $ref: '#/components/parameters/RequestId'
      requestBody:
        required: false
        content:
          application/json:
            schema:
              $ref: '#/components/schemas/BinClose'
      responses:
        '200':
          description: The session after the close.
          headers:
            X-Request-Id:
              $ref: '#/components/headers/RequestId'
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Session'
        '404':
          $ref: '#/components/responses/NotFound'
        '409':
          description: >-
            The session is closed (`session-closed`), or no bin is open and `end_session` is not
            set (`no-open-bin`).
          headers:
            X-Request-Id:
              $ref: '#/components/headers/RequestId'
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '422':
          description: An unknown field, or `end_session` not a boolean (`validation`).
          headers:
            X-Request-Id:
              $ref: '#/components/headers/RequestId'
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '401':
          $ref: '#/components/responses/Unauthorized'
        '429':
          $ref: '#/components/responses/RateLimited'

  /v1/cells:
    post:
      tags: [executor]
      operationId: createCell
      summary: Store a robot cell
      description: |
        A robot cell as the executor sees it (`CellDocument`: versioned, lengths in metres,
        angles in degrees): the robot's base pose, OPW kinematics (a1, a2, b, c1..c4, offsets,
        signs), joint limits, speeds and accelerations, the suction tool, the conveyor's pick
        pose, the bin or pallet pose (with walls), approach and safe heights, the controller
        rate (default 250 Hz), the simulated arm's error model and the home configuration.
        `{"reference": "kr120r2500pro"}` (or `kr150r3100-2`) starts from a reference cell; any
        other member given overrides its value. The stored document is the full one. Every field
        is bounded (README "Limits"); a bad one is a `422` naming it by JSON pointer. Body at most
        64 KiB. The cell keeps the FRM offset its executions learn (`offset`).
      parameters:
        - $ref: '#/components/parameters/RequestId'
      requestBody:
        required: true
        content:
          application/json:
            schema:
              $ref: '#/components/schemas/CellDocument'
      responses:
        '201':
          description: The stored cell.
          headers:
            Location:
              $ref: '#/components/headers/CellLocation'
            X-Request-Id:
              $ref: '#/components/headers/RequestId'
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Cell'
        '400':
          $ref: '#/components/responses/MalformedJson'
        '413':
          $ref: '#/components/responses/BodyTooLarge'
        '415':
          $ref: '#/components/responses/UnsupportedMediaType'
        '422':
          $ref: '#/components/responses/Invalid'
        '401':
          $ref: '#/components/responses/Unauthorized'
        '429':
          $ref: '#/components/responses/RateLimited'
    get:
      tags: [executor]
      operationId: listCells
      summary: List the stored cells
      description: Newest first, `limit` 1..100 (default 20), paged by `page_token`.
      parameters:
        - name: limit
          in: query
          required: false
          description: Cells per page.
          schema:
            type: integer
            minimum: 1
            maximum: 100
        - name: page_token
          in: query
          required: false
          description: The previous page's `next_page_token`.
          schema:
            type: string
            minLength: 1
        - $ref: '#/components/parameters/RequestId'
      responses:
        '200':
          description: One page of cells.
          headers:
            X-Request-Id:
              $ref: '#/components/headers/RequestId'
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/CellPage'
        '400':
          $ref: '#/components/responses/BadQuery'
        '401':
          $ref: '#/components/responses/Unauthorized'
        '429':
          $ref: '#/components/responses/RateLimited'

  /v1/cells/{id}:
    parameters:
      - $ref: '#/components/parameters/CellId'
    get:
      tags: [executor]
      operationId: getCell
      summary: Get a cell
      description: The stored cell document and the FRM offset its executions learned.
      parameters:
        - $ref: '#/components/parameters/RequestId'
      responses:
        '200':
          description: The cell.
          headers:
            X-Request-Id:
              $ref: '#/components/headers/RequestId'
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Cell'
        '404':
          $ref: '#/components/responses/NotFound'
        '401':
          $ref: '#/components/responses/Unauthorized'
        '429':
          $ref: '#/components/responses/RateLimited'
    delete:
      tags: [executor]
      operationId: deleteCell
      summary: Delete a cell
      description: |
        Removes the stored cell and its learned offset. `409` `cell-in-use` while an execution
        of it is queued or running (it would write its offset to a cell that is gone): cancel
        it or wait for it to end. Finished executions keep their own copy of the cell document.
        Orders whose `options.cell` names the deleted id fail when planned.
      parameters:
        - $ref: '#/components/parameters/RequestId'
      responses:
        '204':
          description: Deleted.
          headers:
            X-Request-Id:
              $ref: '#/components/headers/RequestId'
        '404':
          $ref: '#/components/responses/NotFound'
        '409':
          description: '`cell-in-use`: an execution of the cell has not finished.'
          headers:
            X-Request-Id:
              $ref: '#/components/headers/RequestId'
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '401':
          $ref: '#/components/responses/Unauthorized'
        '429':
          $ref: '#/components/responses/RateLimited'

  /v1/jobs/{id}/executions:
    parameters:
      - $ref: '#/components/parameters/JobId'
    post:
      tags: [executor]
      operationId: createExecution
      summary: Execute a plan on a cell
      description: |
        Queues a job of kind `execute` that runs the plan of the succeeded pack job `{id}` on a
        cell: per box (each bin's placement sequence) the joint-space trajectory (pick, lift,
        transfer, approach, place, release, retreat; collision-checked, time-parameterised), the
        placement, the observed pose, the fault recovery module's score, retries, learned
        offsets and manual interventions. `cell` is a stored cell's id, a reference cell's name
        (`kr120r2500pro`, `kr150r3100-2`; a reference cell learns no persistent offset) or an
        inline cell document; the cell is resolved now, so the execution runs what was given.
        `mode`: `simulate` (default: the cell's error model and a simulated top-down camera)
        or `live` (the cell posts each placed box's measured pose to
        `/v1/executions/{id}/observations`). The plan's placements are bounded (2000). A plan
        whose order reserved no `options.buffer` runs with a `warning` event. An
        `Idempotency-Key` works as for orders (keys are shared with orders). The execution is
        durable before the `202`; follow it with `GET /v1/executions/{id}/trajectory`.
      parameters:
        - $ref: '#/components/parameters/IdempotencyKey'
        - $ref: '#/components/parameters/RequestId'
      requestBody:
        required: true
        content:
          application/json:
            schema:
              $ref: '#/components/schemas/ExecutionRequest'
      responses:
        '200':
          description: A replay (same Idempotency-Key and body) of a finished execution.
          headers:
            Location:
              $ref: '#/components/headers/ExecutionLocation'
            Idempotency-Replayed:
              $ref: '#/components/headers/IdempotencyReplayed'
            X-Request-Id:
              $ref: '#/components/headers/RequestId'
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Execution'
        '202':
          description: The execution, queued.
          headers:
            Location:
              $ref: '#/components/headers/ExecutionLocation'
            Retry-After:
              $ref: '#/components/headers/RetryAfterUnfinished'
            X-Request-Id:
              $ref: '#/components/headers/RequestId'
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Execution'
        '400':
          $ref: '#/components/responses/MalformedJson'
        '404':
          $ref: '#/components/responses/NotFound'
        '409':
          description: The job is not a succeeded pack job (`no-plan`).
          headers:
            X-Request-Id:
              $ref: '#/components/headers/RequestId'
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '413':
          $ref: '#/components/responses/BodyTooLarge'
        '415':
          $ref: '#/components/responses/UnsupportedMediaType'
        '422':
          $ref: '#/components/responses/Invalid'
        '503':
          $ref: '#/components/responses/QueueFull'
        '401':
          $ref: '#/components/responses/Unauthorized'
        '429':
          $ref: '#/components/responses/RateLimited'

  /v1/executions/{id}:
    parameters:
      - $ref: '#/components/parameters/ExecutionId'
    get:
      tags: [executor]
      operationId: getExecution
      summary: Get an execution
      description: |
        The execute job (also `GET /v1/jobs/{id}`): status, progress (boxes placed of the plan's
        placements), and once succeeded the summary as `result`. `ETag` and `If-None-Match` as
        for jobs.
      parameters:
        - $ref: '#/components/parameters/RequestId'
      responses:
        '200':
          description: The execution.
          headers:
            ETag:
              $ref: '#/components/headers/ETag'
            X-Request-Id:
              $ref: '#/components/headers/RequestId'
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Execution'
        '304':
          description: Not modified (`If-None-Match` matched the ETag).
          headers:
            ETag:
              $ref: '#/components/headers/ETag'
        '404':
          $ref: '#/components/responses/NotFound'
        '401':
          $ref: '#/components/responses/Unauthorized'
        '429':
          $ref: '#/components/responses/RateLimited'
    delete:
      tags: [executor]
      operationId: deleteExecution
      summary: Delete a finished execution
      description: Removes a finished execution, its event log and its observations.
      parameters:
        - $ref: '#/components/parameters/RequestId'
      responses:
        '204':
          description: Deleted.
          headers:
            X-Request-Id:
              $ref: '#/components/headers/RequestId'
        '404':
          $ref: '#/components/responses/NotFound'
        '409':
          description: Not finished (`not-deletable`); cancel it first.
          headers:
            X-Request-Id:
              $ref: '#/components/headers/RequestId'
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '401':
          $ref: '#/components/responses/Unauthorized'
        '429':
          $ref: '#/components/responses/RateLimited'

  /v1/executions/{id}/cancel:
    parameters:
      - $ref: '#/components/parameters/ExecutionId'
    post:
      tags: [executor]
      operationId: cancelExecution
      summary: Cancel an execution
      description: |
        Queued: canceled at once (`200`). Running: `202`; the worker stops between two events,
        or while it waits for an observation, within a heartbeat.
      parameters:
        - $ref: '#/components/parameters/RequestId'
      responses:
        '200':
          description: Canceled.
          headers:
            X-Request-Id:
              $ref: '#/components/headers/RequestId'
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Execution'
        '202':
          description: The cancel is requested.
          headers:
            X-Request-Id:
              $ref: '#/components/headers/RequestId'
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Execution'
        '404':
          $ref: '#/components/responses/NotFound'
        '409':
          description: Already finished (`not-cancelable`).
          headers:
            X-Request-Id:
              $ref: '#/components/headers/RequestId'
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '401':
          $ref: '#/components/responses/Unauthorized'
        '429':
          $ref: '#/components/responses/RateLimited'

  /v1/executions/{id}/trajectory:
    parameters:
      - $ref: '#/components/parameters/ExecutionId'
    get:
      tags: [executor]
      operationId: streamTrajectory
      summary: Stream an execution's trajectory and events
      description: |
        The execution's event log as NDJSON (`application/x-ndjson`), one `TrajectoryEvent` a
        line: `{"seq": n, "type": ..., ...}` with seq 1, 2, 3, ... without gaps. Types: `status`
        (the job's state changes), `warning`, `bin`, `segment` (a stage's joint trajectory,
        `TrajectorySegment`: knots with edge timings, or blended points with velocities), `attempt`, `sensed`, `fault_score`, `retry`, `offset`,
        `manual_intervention`, `placed`, `observation_awaited` (live: what the cell must post
        next), `restart` (a simulated execution rerun after its worker stopped: the lines before
        it are superseded) and `done` (with the `summary`); clients ignore types they do not
        know. The stream follows the execution until it finishes, then closes; a blank line is
        a keepalive after `--sse-heartbeat-ms` without an event. It starts after `?after=SEQ`
        (default 0: from the first line), so a reader that reconnects misses nothing and sees
        nothing twice. `?samples=true` replaces each segment's knots by samples at the cell's
        controller rate (`{"t", "q_deg"}`; a segment longer than 100000 samples keeps its
        knots). With `Accept: text/event-stream` the same lines are sent as SSE (`id: <seq>`,
        `event: <type>`, `data: <line>`), resumed by `Last-Event-ID`. The server reads a page
        of events at a time (64; 8 with samples; at most 256 KiB per write) and reads the next
        only once the socket took the previous one, so a slow reader never grows its memory.
      parameters:
        - name: after
          in: query
          required: false
          description: Start after this event seq.
          schema:
            type: integer
            minimum: 0
        - name: samples
          in: query
          required: false
          description: Expand segments at the controller rate.
          schema:
            type: string
            enum: ['true', 'false']
        - name: Last-Event-ID
          in: header
          required: false
          description: SSE resumption; overrides `after`.
          schema:
            type: string
            pattern: '^[0-9]+$'
        - $ref: '#/components/parameters/RequestId'
      responses:
        '200':
          description: The stream.
          headers:
            X-Request-Id:
              $ref: '#/components/headers/RequestId'
          content:
            application/x-ndjson:
              schema:
                type: string
                description: One TrajectoryEvent as JSON per line.
            text/event-stream:
              schema:
                type: string
                description: SSE events whose `data` is one TrajectoryEvent line.
        '400':
          $ref: '#/components/responses/BadQuery'
        '404':
          $ref: '#/components/responses/NotFound'
        '401':
          $ref: '#/components/responses/Unauthorized'
        '429':
          $ref: '#/components/responses/RateLimited'

  /v1/executions/{id}/observations:
    parameters:
      - $ref: '#/components/parameters/ExecutionId'
    post:
      tags: [executor]
      operationId: postObservation
      summary: Report where a placed box is (live mode)
      description: |
        A live cell's measurement of the box it just placed, for the attempt the stream's last
        `observation_awaited` names: its base centre and yaw in the bin frame (metres, degrees),
        or `"pose": null` when the box is not seen (a manual intervention). The FRM then decides:
        next box, retry, or manual intervention. The same observation again is `200` with
        `Idempotency-Replayed: true`; another pose for an answered attempt is `409`
        `observation-conflict`; an attempt that is not awaited (or an execution not running) is
        `409` `not-awaited`; a simulated execution is `409` `not-live`. Without an observation
        within the execution's `observation_timeout_s` (default 60 s) the execution fails:
        the cell needs a manual intervention. Body at most 4 KiB.

        With an `Idempotency-Key` (per execution) the first `2xx` answer is kept durably and
        given again (`Idempotency-Replayed: true`) to every request with that key and the same
        body, also after the execution has moved on or finished; the key with another body is
        `422` `idempotency-key-reuse`. Problems are not kept: the same key may be retried after
        a `409` or a `503`.
      parameters:
        - $ref: '#/components/parameters/RequestId'
        - $ref: '#/components/parameters/IdempotencyKey'
      requestBody:
        required: true
        content:
          application/json:
            schema:
              $ref: '#/components/schemas/Observation'
      responses:
        '200':
          description: >-
            A replay of an observation already accepted (or, with an Idempotency-Key, the first
            answer given under it).
          headers:
            Idempotency-Replayed:
              $ref: '#/components/headers/IdempotencyReplayed'
            X-Request-Id:
              $ref: '#/components/headers/RequestId'
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ObservationAccepted'
        '202':
          description: Accepted; the execution goes on.
          headers:
            X-Request-Id:
              $ref: '#/components/headers/RequestId'
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ObservationAccepted'
        '400':
          $ref: '#/components/responses/MalformedJson'
        '404':
          $ref: '#/components/responses/NotFound'
        '409':
          description: '`not-live`, `not-awaited` or `observation-conflict`.'
          headers:
            X-Request-Id:
              $ref: '#/components/headers/RequestId'
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '413':
          $ref: '#/components/responses/BodyTooLarge'
        '415':
          $ref: '#/components/responses/UnsupportedMediaType'
        '422':
          $ref: '#/components/responses/Invalid'
        '401':
          $ref: '#/components/responses/Unauthorized'
        '429':
          $ref: '#/components/responses/RateLimited'

  /healthz:
    get:
      tags: [operations]
      operationId: getHealth
      security: []  # open, with or without keys
      summary: Liveness
      description: Answers while the process serves HTTP.
      responses:
        '200':
          description: Alive.
          headers:
            X-Request-Id:
              $ref: '#/components/headers/RequestId'
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Health'
              examples:
                ok:
                  value: {status: ok}
    head:
      tags: [operations]
      operationId: headHealth
      security: []  # open, with or without keys
      summary: Liveness, without a body
      description: '`GET /healthz` without the body.'
      responses:
        '200':
          description: Alive.
          headers:
            X-Request-Id:
              $ref: '#/components/headers/RequestId'

  /readyz:
    get:
      tags: [operations]
      operationId: getReadiness
      security: []  # open, with or without keys
      summary: Readiness
      description: >-
        Ready when the store answers and at least one worker thread is alive (started and not
        exited: a pool that is busy packing, or whose threads have not run yet, is ready).
      responses:
        '200':
          description: Ready to take orders.
          headers:
            X-Request-Id:
              $ref: '#/components/headers/RequestId'
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Readiness'
              examples:
                ready:
                  value: {status: ready, workers: 2}
        '503':
          description: The store is unreadable or no worker is alive (`not-ready`).
          headers:
            X-Request-Id:
              $ref: '#/components/headers/RequestId'
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
              examples:
                notReady:
                  value:
                    type: urn:jampacker:problem:not-ready
                    title: Not ready
                    status: 503
                    detail: no worker is alive

  /metrics:
    get:
      tags: [operations]
      operationId: getMetrics
      security:
        - {}
        - apiKey: []  # with --require-keys: a key of scope admin (bearer schemes list no scopes)
      summary: Prometheus metrics
      description: |
        `jampacker_http_requests_total{route,method,status}`,
        `jampacker_http_request_duration_seconds{route}` (histogram), `jampacker_jobs{state}`,
        `jampacker_queue_depth`, `jampacker_workers_busy`, `jampacker_workers_total`. `route` is the
        route template (`/v1/jobs/{id}`), never the raw path. With `--require-keys`, admin keys only.
      responses:
        '401':
          $ref: '#/components/responses/Unauthorized'
        '403':
          $ref: '#/components/responses/Forbidden'
        '429':
          $ref: '#/components/responses/RateLimited'
        '200':
          description: Prometheus text exposition format 0.0.4.
          headers:
            X-Request-Id:
              $ref: '#/components/headers/RequestId'
          content:
            text/plain:
              schema:
                type: string
              examples:
                metrics:
                  value: |
                    # TYPE jampacker_queue_depth gauge
                    jampacker_queue_depth 0

  /openapi.yaml:
    get:
      tags: [operations]
      operationId: getOpenApi
      security: []  # open, with or without keys
      summary: This document
      description: The OpenAPI description of the service, as YAML.
      responses:
        '200':
          description: OpenAPI 3.1 YAML.
          headers:
            X-Request-Id:
              $ref: '#/components/headers/RequestId'
          content:
            application/yaml:
              schema:
                type: string

  /viewer/{file}:
    parameters:
      - name: file
        in: path
        required: true
        description: |
          A file of the viewer: `index.html` (the page, also served as `/viewer/`),
          `viewer-<hash>.js` (the bundle the page names) or `cell-<reference>.json`
          (`kr120r2500pro`, `kr150r3100-2`: a reference cell's document, for drawing the arm).
          At most 128 characters of `[A-Za-z0-9._-]`, not starting with `.`; looked up in the
          embedded files only, never on a file system.
        schema:
          type: string
          maxLength: 128
          pattern: '^[A-Za-z0-9_-][A-Za-z0-9._-]*$'
          examples: [index.html]
    get:
      tags: [viewer]
      operationId: getViewerFile
      security: []  # open, with or without keys: the page sends its key to /v1 itself
      summary: The 3D viewer page and its files
      description: |
        The browser viewer (three.js, embedded in the binary at build time) is the page
        `/viewer/` (the same as `/viewer/index.html`; `/viewer` answers `308` to `/viewer/` with
        the same query, so that the page's relative URLs resolve). Open `/viewer/?job=ID` for a
        plan (one tab per bin, boxes coloured by SKU, support or CoM margin, labels on hover,
        step-by-step playback in `sequence` order) or `/viewer/?execution=ID` for an
        execution's robot trajectory; the page reads these parameters, the server does not.
        With `--require-keys` add the key as the URL fragment, `#key=KEY` (not sent in the URL;
        the page sends it as `Authorization: Bearer`). A binary built without Node.js has no
        viewer (`404`).

        The page is `text/html`, `Cache-Control: no-cache`, with a `Content-Security-Policy`;
        the bundle is named by its content hash (`Cache-Control: public, max-age=31536000,
        immutable`); both carry an `ETag` and answer `If-None-Match` with `304`. The reference
        cells' documents are `application/json`.
      parameters:
        - $ref: '#/components/parameters/RequestId'
      responses:
        '200':
          description: The file.
          headers:
            Cache-Control:
              $ref: '#/components/headers/ViewerCacheControl'
            X-Request-Id:
              $ref: '#/components/headers/RequestId'
          content:
            text/html:
              schema:
                type: string
            text/javascript:
              schema:
                type: string
            application/json:
              schema:
                type: object
        '304':
          description: '`If-None-Match` matched the file''s `ETag`.'
          headers:
            X-Request-Id:
              $ref: '#/components/headers/RequestId'
        '404':
          $ref: '#/components/responses/NotFound'

components:
  parameters:
    JobId:
      name: id
      in: path
      description: A job id as returned by `POST /v1/orders`.
      required: true
      schema:
        type: string
        minLength: 1
        examples: [j0123456789abcdef0123456789abcdef]
    SessionId:
      name: id
      in: path
      description: A session id as returned by `POST /v1/sessions`.
      required: true
      schema:
        type: string
        minLength: 1
        examples: [s0123456789abcdef0123456789abcdef]
    CellId:
      name: id
      in: path
      description: A cell id as returned by `POST /v1/cells`.
      required: true
      schema:
        type: string
        minLength: 1
        examples: [c0123456789abcdef0123456789abcdef]
    ExecutionId:
      name: id
      in: path
      description: An execution's job id as returned by `POST /v1/jobs/{id}/executions`.
      required: true
      schema:
        type: string
        minLength: 1
        examples: [j0123456789abcdef0123456789abcdef]
    BinIndex:
      name: k
      in: path
      required: true
      description: >-
        The bin's index in the plan (`bins[k].index`), a decimal integer from 0; anything else
        is a `400` (pointer `/path/k`), a bin the plan does not have a `404`.
      schema:
        type: string
        pattern: '^[0-9]+$'
    PictureStep:
      name: step
      in: query
      required: false
      description: >-
        Draw only the first `step` placements in `sequence` order (0 .. the bin's placements;
        default: all). Out of range or not an integer: `400`, pointer `/query/step`.
      schema:
        type: integer
        minimum: 0
    PictureWidth:
      name: width
      in: query
      required: false
      description: The picture's width in pixels (default 800); otherwise `400`, `/query/width`.
      schema:
        type: integer
        minimum: 64
        maximum: 4096
        default: 800
    IdempotencyKey:
      name: Idempotency-Key
      in: header
      description: |
        1..255 printable ASCII characters. The same key with a byte-identical body returns the
        original job; with another body the request is rejected (`idempotency-key-reuse`).
        Recommended on every POST, so that a request that timed out can be retried safely.
      required: false
      schema:
        type: string
        minLength: 1
        maxLength: 255
        pattern: '^[\x20-\x7E]+$'
        examples: [order-PO-1-attempt]
    Prefer:
      name: Prefer
      in: header
      description: |
        RFC 7240 `wait=N` (integer seconds, capped at 60): hold the answer until the job finishes
        or N seconds pass.
      required: false
      schema:
        type: string
        pattern: '^wait=[0-9]+$'
        examples: [wait=10]
    RequestId:
      name: X-Request-Id
      in: header
      description: Echoed in the response if it is at most 128 safe characters; otherwise one is generated.
      required: false
      schema:
        type: string
        maxLength: 128
        examples: [req-42]

  headers:
    ViewerCacheControl:
      description: '`no-cache` for the page, `public, max-age=31536000, immutable` for its bundle.'
      schema:
        type: string
        examples: [no-cache]
    Location:
      description: The job's URL.
      schema:
        type: string
        pattern: '^/v1/jobs/[^/]+$'
        examples: [/v1/jobs/j0123456789abcdef0123456789abcdef]
    CellLocation:
      description: The cell's URL.
      schema:
        type: string
        pattern: '^/v1/cells/[^/]+$'
    ExecutionLocation:
      description: The execution's URL.
      schema:
        type: string
        pattern: '^/v1/executions/[^/]+$'
    SessionLocation:
      description: The session's URL.
      schema:
        type: string
        pattern: '^/v1/sessions/[^/]+$'
        examples: [/v1/sessions/s0123456789abcdef0123456789abcdef]
    RetryAfter:
      description: Seconds to wait before polling (or, for `503`, before retrying).
      schema:
        type: integer
        minimum: 0
        examples: [1]
    RetryAfterUnfinished:
      description: Sent while the job is queued or running; seconds to wait before polling again.
      schema:
        type: integer
        minimum: 0
        examples: [1]
    ETag:
      description: '`"<id>.<version>"`; changes with every change of the job.'
      schema:
        type: string
        pattern: '^"[^"]+\.[0-9]+"$'
        examples: ['"j0123456789abcdef0123456789abcdef.3"']
    PictureETag:
      description: >-
        The job's ETag with the picture's bin, step, width and format: the same picture of the
        same job version has the same tag.
      schema:
        type: string
        examples: ['"j0123456789abcdef0123456789abcdef.3.bin0.-1.800.png"']
    PreferenceApplied:
      description: '`wait=N` when the held request ended with the finished job.'
      schema:
        type: string
        pattern: '^wait=[0-9]+$'
        examples: [wait=10]
    IdempotencyReplayed:
      description: '`true` when the answer is the original job of an earlier request with the same key and body.'
      schema:
        type: string
        enum: ['true']
    RequestId:
      description: The request's id (the client's `X-Request-Id` if acceptable, else generated).
      schema:
        type: string
        minLength: 1
        maxLength: 128
        examples: [req-42]
    Allow:
      description: The methods the path supports.
      schema:
        type: string
        examples: ['GET, HEAD, DELETE']

  securitySchemes:
    apiKey:
      type: http
      scheme: bearer
      description: |
        `Authorization: Bearer jpk_<64 hex digits>`, a key made by `jampacker keys create --name
        NAME --scope orders|admin` (shown once; the server keeps only its SHA-256). Required with
        `serve --require-keys`, ignored without.

  responses:
    Unauthorized:
      description: |
        With `--require-keys`: no `Authorization: Bearer` key, or one that is malformed, unknown or
        revoked (`unauthorized`).
      headers:
        WWW-Authenticate:
          description: '`Bearer realm="jampacker"`, with `error="invalid_token"` when a key was sent.'
          schema:
            type: string
            examples: ['Bearer realm="jampacker", error="invalid_token"']
        X-Request-Id:
          $ref: '#/components/headers/RequestId'
      content:
        application/problem+json:
          schema:
            $ref: '#/components/schemas/Problem'
          examples:
            unauthorized:
              value:
                type: urn:jampacker:problem:unauthorized
                title: Unauthorized
                status: 401
                detail: 'this server needs an API key: Authorization: Bearer <key>'
    Forbidden:
      description: The key's scope is `orders`; the route needs `admin` (`forbidden`).
      headers:
        WWW-Authenticate:
          description: '`Bearer realm="jampacker", error="insufficient_scope", scope="admin"`.'
          schema:
            type: string
        X-Request-Id:
          $ref: '#/components/headers/RequestId'
      content:
        application/problem+json:
          schema:
            $ref: '#/components/schemas/Problem'
    RateLimited:
      description: |
        With `--require-keys`: the key made more than `--rate-limit-burst` requests at once or
        more than `--rate-limit-rps` a second (`rate-limited`).
      headers:
        Retry-After:
          description: Seconds until the key may make its next request (rounded up, >= 1).
          schema:
            type: integer
            minimum: 1
            examples: [1]
        X-Request-Id:
          $ref: '#/components/headers/RequestId'
      content:
        application/problem+json:
          schema:
            $ref: '#/components/schemas/Problem'
          examples:
            rateLimited:
              value:
                type: urn:jampacker:problem:rate-limited
                title: Too Many Requests
                status: 429
                detail: this API key made too many requests; retry in 1 s
    NotFound:
      description: No such job, or no such path (`not-found`).
      headers:
        X-Request-Id:
          $ref: '#/components/headers/RequestId'
      content:
        application/problem+json:
          schema:
            $ref: '#/components/schemas/Problem'
          examples:
            notFound:
              $ref: '#/components/examples/NotFoundProblem'
    MethodNotAllowed:
      description: A known path with a method it does not support (`method-not-allowed`).
      headers:
        Allow:
          $ref: '#/components/headers/Allow'
        X-Request-Id:
          $ref: '#/components/headers/RequestId'
      content:
        application/problem+json:
          schema:
            $ref: '#/components/schemas/Problem'
          examples:
            methodNotAllowed:
              value:
                type: urn:jampacker:problem:method-not-allowed
                title: Method not allowed
                status: 405
                detail: PUT is not allowed on /v1/jobs/{id}
    RequestTimeout:
      description: |
        The request's header or body did not arrive within `--header-timeout-ms` /
        `--read-timeout-ms`, e.g. a body shorter than its `Content-Length` (`request-timeout`).
        The connection is closed.
      headers:
        X-Request-Id:
          $ref: '#/components/headers/RequestId'
      content:
        application/problem+json:
          schema:
            $ref: '#/components/schemas/Problem'
          examples:
            bodyTimeout:
              value:
                type: urn:jampacker:problem:request-timeout
                title: Request Timeout
                status: 408
                detail: the request body did not arrive within 30000 ms (--read-timeout-ms)
    NotImplemented:
      description: A method HTTP does not define (`not-implemented`), on any path.
      headers:
        X-Request-Id:
          $ref: '#/components/headers/RequestId'
      content:
        application/problem+json:
          schema:
            $ref: '#/components/schemas/Problem'
          examples:
            notImplemented:
              value:
                type: urn:jampacker:problem:not-implemented
                title: Not Implemented
                status: 501
                detail: >-
                  the method 'BREW' is not implemented; this server serves GET, HEAD, POST,
                  DELETE
    TooManyConnections:
      description: |
        Any request, on a connection beyond `--max-connections`, or beyond
        `--max-connections-per-client` from one client address (`too-many-connections`). Sent as
        soon as the connection is accepted, before a request is read; the connection is closed.
      headers:
        Retry-After:
          $ref: '#/components/headers/RetryAfter'
        X-Request-Id:
          $ref: '#/components/headers/RequestId'
      content:
        application/problem+json:
          schema:
            $ref: '#/components/schemas/Problem'
          examples:
            perClient:
              value:
                type: urn:jampacker:problem:too-many-connections
                title: Service Unavailable
                status: 503
                detail: >-
                  this client address has its most connections open
                  (--max-connections-per-client 128); reuse one, or retry later
    BodyTooLarge:
      description: The body is larger than `--max-body-bytes` (`body-too-large`).
      headers:
        X-Request-Id:
          $ref: '#/components/headers/RequestId'
      content:
        application/problem+json:
          schema:
            $ref: '#/components/schemas/Problem'
          examples:
            tooLarge:
              value:
                type: urn:jampacker:problem:body-too-large
                title: Body too large
                status: 413
                detail: the body exceeds 8388608 bytes
    UnsupportedMediaType:
      description: >-
        Content-Type is not `application/json`, `application/xml` or `text/xml`
        (`unsupported-media-type`).
      headers:
        X-Request-Id:
          $ref: '#/components/headers/RequestId'
      content:
        application/problem+json:
          schema:
            $ref: '#/components/schemas/Problem'
          examples:
            unsupported:
              value:
                type: urn:jampacker:problem:unsupported-media-type
                title: Unsupported media type
                status: 415
                detail: 'Content-Type must be application/json (or application/xml: a VMAC order.xml)'
    QueueFull:
      description: >-
        `--max-queue` jobs are already queued (`queue-full`), or the store cannot take the write
        now (`unavailable`: busy, or its disk is full; nothing was written, retry with the same
        Idempotency-Key).
      headers:
        Retry-After:
          $ref: '#/components/headers/RetryAfter'
        X-Request-Id:
          $ref: '#/components/headers/RequestId'
      content:
        application/problem+json:
          schema:
            $ref: '#/components/schemas/Problem'
          examples:
            queueFull:
              value:
                type: urn:jampacker:problem:queue-full
                title: Queue full
                status: 503
                detail: 10000 jobs are queued
            diskFull:
              value:
                type: urn:jampacker:problem:unavailable
                title: Service Unavailable
                status: 503
                detail: 'sqlite: execute: database or disk is full (the disk is full)'
    MalformedJson:
      description: The body is not JSON (`malformed-json`).
      headers:
        X-Request-Id:
          $ref: '#/components/headers/RequestId'
      content:
        application/problem+json:
          schema:
            $ref: '#/components/schemas/Problem'
    Invalid:
      description: A field is invalid (`validation`, `errors` by JSON pointer).
      headers:
        X-Request-Id:
          $ref: '#/components/headers/RequestId'
      content:
        application/problem+json:
          schema:
            $ref: '#/components/schemas/Problem'
    BadPicture:
      description: >-
        A bad bin index (`/path/k`), `step` (`/query/step`) or `width` (`/query/width`), or a
        parameter given twice (`bad-request`).
      headers:
        X-Request-Id:
          $ref: '#/components/headers/RequestId'
      content:
        application/problem+json:
          schema:
            $ref: '#/components/schemas/Problem'
    NoPlan:
      description: The job is queued, running, failed or canceled, or executes a plan (`no-plan`).
      headers:
        X-Request-Id:
          $ref: '#/components/headers/RequestId'
      content:
        application/problem+json:
          schema:
            $ref: '#/components/schemas/Problem'
          examples:
            noPlan:
              $ref: '#/components/examples/NoPlanProblem'
    PictureTooLarge:
      description: >-
        The picture would draw more than 200000 placements (`too-large`, pointer
        `/query/step`): ask for fewer with `?step=`.
      headers:
        X-Request-Id:
          $ref: '#/components/headers/RequestId'
      content:
        application/problem+json:
          schema:
            $ref: '#/components/schemas/Problem'
    PicturesBusy:
      description: >-
        Other pictures being drawn hold more than 32 MiB of stored plan text (a plan is read
        whole while drawn; one picture is always let through): retry after `Retry-After`
        (`busy`).
      headers:
        Retry-After:
          $ref: '#/components/headers/RetryAfter'
        X-Request-Id:
          $ref: '#/components/headers/RequestId'
      content:
        application/problem+json:
          schema:
            $ref: '#/components/schemas/Problem'
    BadQuery:
      description: A query parameter is invalid (`bad-request`, pointer `/query/<name>`).
      headers:
        X-Request-Id:
          $ref: '#/components/headers/RequestId'
      content:
        application/problem+json:
          schema:
            $ref: '#/components/schemas/Problem'

  schemas:
    Size3:
      type: array
      description: Extents along x, y, z (z up), in the order's units.
      items:
        type: number
        exclusiveMinimum: 0
        maximum: 1000000
      minItems: 3
      maxItems: 3
    Position3:
      type: array
      description: >-
        Back-left-bottom corner along x, y, z, in the order's units, from the bin's corner; on a
        pallet with `overhang`, x and y may be negative by up to the overhang (z never is).
      items:
        type: number
        minimum: -1000000
        maximum: 2000000
      minItems: 3
      maxItems: 3

    Rotation:
      type: string
      description: '`any`: all 6 axis permutations; `upright`: z stays z (2 orientations); `none`: as given.'
      enum: [any, upright, none]
    Planner:
      type: string
      description: >-
        The core's planner registry (docs/planners.md). `jampack`: internal corner points (Agarwal
        et al.); `ep-ffd`: extreme points, first-fit decreasing; `layered`: same-height layers
        for pallets (Demisse et al.), many variants, the best by the VMAC score; `heightmap`:
        heightmap minimization, one bin open at a time (the quasi-online thesis's oracle; not
        in `auto`); `quasi-online`: the quasi-online policy tree over arrival orders, units in
        the order's order, one bin open at a time (not in `auto`); `auto`: the
        others within the budget (`layered` only for pallets), keeping the plan with the fewest
        bins, then the highest utilization of all bins but the last (pallets: the highest mean
        VMAC score).
      enum: [jampack, ep-ffd, layered, heightmap, quasi-online, auto]

    Bin:
      type: object
      description: The container every bin of the plan has.
      required: [size]
      properties:
        size:
          $ref: '#/components/schemas/Size3'
        max_weight:
          type: number
          minimum: 0
          description: >-
            Maximum total weight per bin, in kilograms (whatever `units` says); unlimited when
            absent.
        walls:
          type: boolean
          default: false
          description: >-
            `false`: open sides, as on a pallet; `true`: a tote or carton whose side walls carry
            lateral contact forces (used by the `equilibrium` level). Only the floor carries
            weight.
        cog_window:
          $ref: '#/components/schemas/CogWindow'
        kind:
          type: string
          enum: [bin, pallet]
          default: bin
          description: >-
            `bin`: a tote, carton or container, units stay inside it; `pallet`: loaded from above
            with open sides (`walls` must be false), units may protrude by `overhang`, and only
            the deck (the footprint [0, size) in x and y) carries weight.
        overhang:
          type: array
          description: >-
            How far a unit may protrude beyond the footprint on each side, `[x, y]` in the
            order's units, each in [0, the bin's size on that axis] (rounded down to the tick
            grid); positions in a plan then range over [-overhang, size + overhang). Implies
            `kind` `pallet`; with `kind` `bin` only `[0, 0]`. Default `[0, 0]`.
          items:
            type: number
            minimum: 0
            maximum: 1000000
          minItems: 2
          maxItems: 2
      examples:
        - size: [1200, 800, 1000]
          max_weight: 500
        - size: [1200, 800, 1500]
          kind: pallet
          overhang: [30, 20]
        - size: [1200, 800, 1500]
          walls: false
          cog_window: {x: [400, 800], y: [250, 550], max_height_fraction: 0.6}
    Range:
      type: array
      description: '`[lo, hi]` in the order''s units, 0 <= lo <= hi <= the bin''s extent on that axis.'
      items:
        type: number
        minimum: 0
        maximum: 1000000
      minItems: 2
      maxItems: 2
    CogWindow:
      type: object
      description: >-
        A window for the combined centre of gravity of each bin (a pallet's load): its x and y
        inside the ranges and its height at most `max_height_fraction` of the load height (the
        highest top). In the order's units, inside the bin's footprint; on the tick grid lo
        rounds up and hi down (the window used lies inside the one given), and a range that then
        holds no grid point is a 422. Checked at every stability level.
      required: [x, y]
      properties:
        x:
          $ref: '#/components/schemas/Range'
        y:
          $ref: '#/components/schemas/Range'
        max_height_fraction:
          type: number
          exclusiveMinimum: 0
          maximum: 1
          default: 1
      examples:
        - {x: [400, 800], y: [250, 550], max_height_fraction: 0.6}
    Item:
      type: object
      description: >-
        One item line: `quantity` identical units of one SKU; a cuboid (`size`) or an
        irregular item (`shape`, without `size` and `rotation`).
      required: [sku]
      oneOf:
        - required: [size]
        - required: [shape]
      properties:
        shape:
          $ref: '#/components/schemas/Shape'

        sku:
          type: string
          minLength: 1
          maxLength: 128
          description: At most 128 bytes of UTF-8, no control characters.
        size:
          $ref: '#/components/schemas/Size3'
        quantity:
          type: integer
          minimum: 1
          maximum: 200000
          default: 1
        weight:
          type: number
          minimum: 0
          default: 0
          description: Per unit, in kilograms (whatever `units` says).
        rotation:
          $ref: '#/components/schemas/Rotation'
          default: any
        allowed_vertical:
          type: array
          minItems: 1
          maxItems: 3
          uniqueItems: true
          items:
            type: string
            enum: [x, y, z]
          description: >-
            The item's own axes (those of `size`) that may stand vertical, each with either yaw
            (Bischoff & Ratcliff's orientation flags): `["y", "z"]` says x never stands up. It
            narrows `rotation` `any` (or absent); with `upright` only `["z"]` is accepted, with
            `none` none; an empty or repeated set, an unknown axis, a conflict or an item with a
            `shape` is a 422 at /items/i/allowed_vertical. The checker verifies it.
        max_load:
          type: number
          minimum: 0
          description: >-
            Kilograms that may rest on a unit's top, as the load path carries it (each unit's
            weight and load split over its supports by contact area); unlimited when absent.
            Checked at every stability level.
        pick_class:
          type: integer
          minimum: 1
          maximum: 5
          description: >-
            Picking-sequence class (1: placed first and lowest .. 5: last and on top); none when
            absent. Units of equal or consecutive classes may swap; units two or more classes
            apart keep their order, in the placement sequence and in what rests on what.
        stackable:
          type: boolean
          default: true
          description: '`false`: nothing may rest on the unit''s top.'
        article:
          type: object
          description: >-
            The VMAC article of the line (a VMAC order.xml's Article), repeated in its pack list.
          required: [id]
          properties:
            id:
              type: string
              minLength: 1
              maxLength: 128
            description:
              type: string
              maxLength: 256
            type:
              type: string
              maxLength: 128
            family:
              type: string
              maxLength: 128
        barcodes:
          type: array
          description: >-
            One barcode per unit (exactly `quantity` of them), unit u's at index u; a pack list
            gives each box its own. Each 1 to 128 bytes of UTF-8, no control characters.
          maxItems: 200000
          items:
            type: string
            minLength: 1
            maxLength: 128
      examples:
        - sku: A
          size: [400, 300, 200]
          quantity: 3
          weight: 4.5
          rotation: any
        - sku: EGGS
          size: [300, 200, 150]
          quantity: 6
          weight: 1.5
          rotation: upright
          pick_class: 5
          stackable: false
    Options:
      type: object
      description: Packing options.
      properties:
        min_support:
          type: number
          minimum: 0
          maximum: 1
          default: 0.75
          description: Fraction of each base that must rest on the floor or on the tops of other units.
        keep_order:
          type: boolean
          default: false
          description: Place items in the given order instead of sorting them first.
        objective:
          type: string
          enum: [min_bins, max_volume]
          default: min_bins
          description: >-
            `min_bins`: every unit, in as few bins as may be. `max_volume` (container loading): as
            much volume as fits into ONE bin, by a random-key genetic search over the units' order
            and the box types' first orientations, decoded by the planner's own single-bin pass
            (at most 5000 passes; the job's time cap stops it earlier with the best plan so far); the units
            left out are in `unpacked` with the reason "left out: no room in the one bin
            (objective max_volume)". With `keep_order` only the given order is tried. Offered by
            jampack and ep-ffd only (422 at /options/objective for the others).
        buffer:
          type: number
          minimum: 0
          maximum: 0.5
          default: 0
          description: >-
            Planning buffer (Jampacker paper, VI-A): a fraction of each unit's x and y extent as
            placed, reserved around it (ceil(buffer x extent) ticks per axis, the box centred);
            reservations never overlap and stay inside the bin, support is judged on the real
            boxes. Every planner reserves it; shaped items and a cog_window refuse a buffer > 0
            (422 at /options/buffer).
        cell:
          type: string
          description: >-
            A reference robot cell (kr120r2500pro, kr150r3100-2) or a stored cell's id (POST
            /v1/cells, the caller's own; resolved when the job is planned: an unknown id fails the
            job): the planners skip candidate positions its arm cannot reach within joint limits
            (tool down at the box's top centre, the tool yaw along the box's x or half a turn
            from it, every 2 cm up to the approach height and at the safe height above it) or
            where the arm, tool and box descending from the approach height would hit the bin or
            the boxes already placed (the executor's collision model); units reachable nowhere
            are unpacked with that reason. Only jampack, ep-ffd and auto consult it (422 at
            /options/cell otherwise).
        stability:
          $ref: '#/components/schemas/StabilityLevel'
          default: support
        com_margin:
          type: number
          minimum: 0
          maximum: 1000
          default: 5
          description: >-
            Millimetres, whatever `units` says: how far inside its contact hull each unit's load
            resultant must lie at the `com` and `equilibrium` levels. Rounded up to the tick grid
            (the plan's `stability.com_margin` states the margin applied).
        friction:
          type: number
          exclusiveMinimum: 0
          maximum: 2
          default: 0.5
          description: Coulomb friction coefficient at every contact (`equilibrium`).
        lateral_g:
          type: number
          minimum: 0
          maximum: 1
          default: 0
          description: >-
            A horizontal inertial load of lateral_g times g along +x, -x, +y and -y under which
            the stack must also stay in equilibrium (`equilibrium`; a forklift, an AGV, a
            conveyor).
        lateral_margin:
          type: number
          minimum: 0
          maximum: 1
          default: 0
          description: >-
            With lateral_g > 0, a reserve in g that the planners keep for a dynamic shake: a unit
            resting on another unit carries its load only on that contact shrunk by
            lateral_margin x half its height on every side (the floor's contacts are whole). The
            plan is guaranteed and checked at lateral_g; the margin costs utilization.
        simulate:
          type: boolean
          default: false
          description: Also drop the plan into a rigid-body simulation (Bullet) and report it.
        shake_g:
          type: number
          minimum: 0
          maximum: 1
          default: 0.2
          description: >-
            The simulation's transport shake, a horizontal acceleration in g applied along +-x
            then +-y; only meaningful with `simulate`.
        quality:
          type: string
          enum: [fast, balanced, best]
          description: >-
            How much improvement search Jampack's plan gets (a biased random-key GA over the unit
            order and orientation, docs/planners.md): deterministic work budgets of about 50 ms,
            1 s and 10 s per order on 2 threads, that wall time as the upper stop. At balanced
            and best the plan never has more bins than EP-FFD's. When absent: fast for the
            service, balanced for `jampacker pack`. Unknown value: 422.
        time_budget_ms:
          type: integer
          minimum: 1
          maximum: 600000
          description: >-
            Instead of `quality`'s budget: Jampack's search runs for exactly this wall time after
            the first plan (not deterministic), EP-FFD's plan a candidate. Out of range: 422.
        layered:
          $ref: '#/components/schemas/LayeredOptions'
        heightmap:
          $ref: '#/components/schemas/HeightmapOptions'
        voxel_mm:
          type: number
          minimum: 1
          maximum: 50
          default: 6.7
          description: >-
            The voxel edge of items with a shape, in millimetres whatever `units` says; the bin
            at most 400 voxels a side.
        quasi_online:
          $ref: '#/components/schemas/QuasiOnlineOptions'
      examples:
        - min_support: 0.75
          keep_order: false
        - stability: equilibrium
          com_margin: 5
          friction: 0.5
          lateral_g: 0.2
          simulate: true
          shake_g: 0.2
    LayeredOptions:
      type: object
      description: >-
        Parameters of the `layered` planner (docs/planners.md); other planners ignore them.
      properties:
        height_tolerance:
          type: number
          minimum: 0
          maximum: 1000
          default: 0
          description: >-
            Millimetres whatever `units` says (rounded down to the tick grid): articles at most
            this much lower than a height group's tallest share its layers.
        layer_fill:
          type: number
          exclusiveMinimum: 0
          maximum: 1
          default: 0.7
          description: A layer is full when its bases cover this share of the pallet's deck.
        variants:
          type: array
          description: >-
            The variant families to try (each multiplies the variants); default all. An empty
            array leaves the paper's plain layering alone (plus `whole_order_jampack`).
          items:
            type: string
            enum: [sort-area, sort-longest-side, sort-weight, turn-articles, turn-pallet,
                   split-pallet, jampack-rest, heavy-centre, unspread, cross-layers, centre-rest,
                   use-overhang]
        whole_order_jampack:
          type: boolean
          default: true
          description: Also try Jampack (with its order search) on the whole order.
    HeightmapOptions:
      type: object
      description: >-
        Parameters of the `heightmap` planner (docs/planners.md, thesis 002 Eq. 2-3 and 3-7);
        other planners ignore them.
      properties:
        resolution:
          type: number
          minimum: 0
          maximum: 1000
          default: 0
          description: >-
            Millimetres whatever `units` says (rounded up to the tick grid): the heightmap's cell.
            0: automatic (the gcd of the bin's base and the item edges, coarsened to at most 100
            cells along the bin's longer side). Never finer than 400 cells a side.
        candidates:
          type: integer
          minimum: 1
          maximum: 10000
          default: 100
          description: N, the lowest-scoring placements checked with the order's stability rules.
        c:
          type: number
          minimum: 0
          maximum: 1000
          default: 1
          description: Eq. 2-3's weight of X + Y (cells).
        beta:
          type: number
          minimum: 0
          maximum: 1000
          default: 10
          description: Eq. 3-7's weight of the supported share of the item's base.
    QuasiOnlineOptions:
      type: object
      description: >-
        Parameters of the `quasi-online` planner (docs/planners.md, thesis 002 §3-3, §3-4,
        Appendix A); its oracle reads `heightmap`. Other planners ignore them.
      properties:
        lookahead:
          type: integer
          minimum: 0
          maximum: 10
          default: 1
          description: How many next units are known at each arrival decision.
        decision_budget_ms:
          type: integer
          minimum: 1
          maximum: 60000
          default: 100
          description: >-
            Wall time per arrival decision; when the policy tree cannot be searched in it, the
            heightmap oracle's own placement is taken and counted in
            `stats.quasi_online.fallbacks`.
        window_units:
          type: integer
          minimum: 0
          maximum: 10000
          default: 0
          description: >-
            Sliding window (thesis §3-4): at most this many units a bin before the next opens;
            0: a bin closes when the next unit fits it nowhere.
    StabilityLevel:
      type: string
      description: >-
        What a plan guarantees about staying put; each level includes the ones before it
        (docs/stability.md). `support`: each base at least `min_support` supported. `com`: and
        every unit's centre of mass, with everything resting on it, inside the convex hull of
        its contact region with `com_margin` to spare. `equilibrium`: and the stack in static
        equilibrium with friction (`friction`, `lateral_g`) at every step of the placement
        sequence. Weights are kilograms; a weight of 0 means uniform density.
      enum: [support, com, equilibrium]
    Order:
      type: object
      description: A bin and the items to pack into as few such bins as possible.
      required: [bin, items]
      properties:
        order_id:
          type: string
          maxLength: 256
          description: The client's reference, echoed in the job and the plan; at most 256 bytes of UTF-8, no control characters.
        units:
          type: string
          enum: [mm, cm, m, in]
          default: mm
          description: >-
            The length unit of every size and position, in the order and its plan (sizes keep
            their numbers). Weights are always kilograms.
        callback_url:
          type: string
          format: uri
          maxLength: 2048
          description: >-
            Where to POST the job document (the body of `GET /v1/jobs/{id}`) once the job has
            succeeded, failed or been canceled, signed with the `Jampacker-Signature` header
            `t=<unix seconds>,v1=<hex HMAC-SHA256(secret, t + "." + body)>` (README
            "Callbacks"). An absolute `http://` or `https://` URL of at most 2048 bytes: no user
            information, no fragment, RFC 3986 characters in path and query. Its host must be or
            resolve to public addresses only: private, loopback, link-local, unique-local,
            multicast, unspecified and reserved IPv4 and IPv6 addresses (IPv4-mapped ones
            included) are refused with 422 unless the server runs with
            `--allow-private-callbacks`, and checked again before every attempt. A non-2xx
            answer, a timeout or a refused address is retried with exponential backoff and
            jitter (from `--callback-retry-initial-ms`, 1 s, doubling up to 5 min) until
            `--callback-retry-window-ms` (1 h) after the job finished, at most 50 attempts;
            each attempt is a `callback` event of the job. Redirects are not followed; https
            certificates are verified against the system's CA store.
        planner:
          $ref: '#/components/schemas/Planner'
          default: jampack
        bin:
          $ref: '#/components/schemas/Bin'
        items:
          type: array
          minItems: 1
          maxItems: 10000
          items:
            $ref: '#/components/schemas/Item'
          description: At most 10000 lines and 200000 units in all.
        options:
          $ref: '#/components/schemas/Options'
      examples:
        - order_id: PO-1
          units: mm
          planner: jampack
          bin: {size: [1200, 800, 1000], max_weight: 500}
          items:
            - {sku: A, size: [400, 300, 200], quantity: 3, weight: 4.5, rotation: any}
          options: {min_support: 0.75, keep_order: false}

    Shape:
      type: object
      description: >-
        An irregular item (issue 10), in the order's units: a primitive or an inline mesh,
        voxelized at `options.voxel_mm`, aligned by PCA, set on its most probable resting faces
        and yawed in pi/4 steps. Orders with shapes are planned by `heightmap` only.
      oneOf:
        - required: [primitive]
        - required: [mesh]
      properties:
        primitive:
          type: string
          enum: [cylinder, sphere, torus, l-block]
          description: >-
            cylinder: radius, height; sphere: radius; torus: radius (of the tube's centre
            circle), tube (< radius); l-block: size [x, y, z], thickness (at most x and z).
        radius:
          type: number
          exclusiveMinimum: 0
          maximum: 1000000
        height:
          type: number
          exclusiveMinimum: 0
          maximum: 1000000
        tube:
          type: number
          exclusiveMinimum: 0
          maximum: 1000000
        thickness:
          type: number
          exclusiveMinimum: 0
          maximum: 1000000
        size:
          $ref: '#/components/schemas/Size3'
        mesh:
          type: object
          required: [format, data]
          properties:
            format:
              type: string
              enum: [stl, obj, ply]
            data:
              type: string
              description: >-
                The file, base64 (RFC 4648, no line breaks): a closed surface, at most 8 MiB
                decoded and 200000 triangles. PLY: vertex x, y, z float or double, list
                lengths uchar, element counts within the file's size.
      examples:
        - primitive: cylinder
          radius: 33
          height: 115
    Placement:
      type: object
      description: One unit in a bin.
      required: [sku, unit, position, size, sequence, support]
      properties:
        sku:
          type: string
        unit:
          type: integer
          minimum: 0
          description: 0 .. quantity-1 within the SKU's line.
        position:
          $ref: '#/components/schemas/Position3'
        size:
          $ref: '#/components/schemas/Size3'
          description: As placed and as used, on the order's tick grid (README "Exact geometry").
        sequence:
          type: integer
          minimum: 0
          description: The order in which a robot places the units of this bin, from 0.
        support:
          type: number
          minimum: 0
          maximum: 1
          description: Fraction of the base resting on the floor or on tops.
        com_margin:
          type: [number, 'null']
          description: >-
            Millimetres (whatever `units` says), to 0.01 mm: the signed distance from the
            resultant of the unit's weight and load to the edge of the convex hull of its
            contact region, > 0 inside; null for a unit that touches nothing below. Absent in
            plans written before it was reported.
        load:
          type: [number, 'null']
          minimum: 0
          description: >-
            Kilograms resting on the unit's top, as the load path carries it, to 0.001 kg (null
            only if the weights are too large to sum). Absent in older plans.
        pose:
          type: integer
          minimum: 0
          description: >-
            Shaped items only: the index of the voxel model's pose placed; `size` is then its
            voxel bounding box.
        rotation:
          type: array
          minItems: 9
          maxItems: 9
          items:
            type: number
          description: Shaped items only, row-major 3 x 3, from the given frame to the bin's.
        voxels:
          type: integer
          minimum: 1
          description: Shaped items only, the pose's voxel count.
        rest_probability:
          type: number
          minimum: 0
          maximum: 1
          description: >-
            Shaped items only, the quasi-static probability of the pose's resting face; 0 for
            the PCA fallback pose.
    PlanBin:
      type: object
      description: One packed bin.
      required: [index, size, utilization, weight, placements]
      properties:
        index:
          type: integer
          minimum: 0
        size:
          $ref: '#/components/schemas/Size3'
        utilization:
          type: number
          minimum: 0
          maximum: 1
        weight:
          type: number
          minimum: 0
          description: Total weight of the bin's units, in kilograms.
        cog:
          type: array
          description: >-
            The combined centre of gravity [x, y, z] of the bin's units, in the order's units,
            rounded to the tick grid; [0, 0, 0] for an empty bin. Absent in older plans.
          items:
            type: [number, 'null']
          minItems: 3
          maxItems: 3
        score:
          $ref: '#/components/schemas/PalletScore'
        placements:
          type: array
          items:
            $ref: '#/components/schemas/Placement'
    ValueOfRaw:
      type: object
      required: [raw, value]
      properties:
        raw:
          type: number
        value:
          type: number
          minimum: 0
          maximum: 1
    PalletScore:
      type: object
      description: >-
        Pallet bins only: the VMAC competition's "as planned" palletizing score (Config1) and
        every term (docs/palletizing-score.md). Ratios to 6 decimals; lengths in the order's
        units; `missing` is the plan's unpacked units.
      required: [score, right_stuff, boxes, errors, missing, overhang, volume_density,
                 overlap_fraction, connections_below, cog_inverse_relative_height,
                 cog_relative_offset, height, weight, cog, cog_offset, error_kinds,
                 error_messages]
      properties:
        score:
          type: number
          minimum: 0
          maximum: 100
        right_stuff:
          type: number
          minimum: 0
          maximum: 1
        boxes:
          type: integer
          minimum: 0
        errors:
          type: integer
          minimum: 0
        missing:
          type: integer
          minimum: 0
        overhang:
          $ref: '#/components/schemas/ValueOfRaw'
        volume_density:
          type: number
        overlap_fraction:
          type: number
        connections_below:
          $ref: '#/components/schemas/ValueOfRaw'
        cog_inverse_relative_height:
          type: number
        cog_relative_offset:
          $ref: '#/components/schemas/ValueOfRaw'
        height:
          type: number
        weight:
          type: number
          description: Kilograms.
        cog:
          type: array
          items:
            type: number
          minItems: 3
          maxItems: 3
        cog_offset:
          type: array
          items:
            type: number
          minItems: 2
          maxItems: 2
        error_kinds:
          type: object
          description: >-
            Errors per kind (unordered, sequence, overhang, support, rests_on_later,
            intersects, weight, height).
          additionalProperties:
            type: integer
            minimum: 1
        error_messages:
          type: array
          description: The first 20 errors in words.
          maxItems: 20
          items:
            type: string
    Unpacked:
      type: object
      description: Units that fit no empty bin (size or weight); not an error.
      required: [sku, quantity, reason]
      properties:
        sku:
          type: string
        quantity:
          type: integer
          minimum: 1
        reason:
          type: string
    Stats:
      type: object
      description: Figures about the whole plan.
      required: [bins, units, placed, utilization, volume_lower_bound, top_down_buildable, elapsed_ms]
      properties:
        bins:
          type: integer
          minimum: 0
        units:
          type: integer
          minimum: 0
        placed:
          type: integer
          minimum: 0
        utilization:
          type: number
          minimum: 0
          maximum: 1
        volume_lower_bound:
          type: integer
          minimum: 0
          description: ceil(volume of packable units / bin volume).
        top_down_buildable:
          type: boolean
        elapsed_ms:
          type: number
          minimum: 0
        score:
          type: object
          description: Pallet bins only; the mean of the pallets' scores and each of them.
          required: [mean, pallets]
          properties:
            mean:
              type: number
              minimum: 0
              maximum: 100
            pallets:
              type: array
              items:
                type: number
                minimum: 0
                maximum: 100
        variant:
          type: string
          description: >-
            The `layered` planner's winning variant (e.g.
            "area,turn0,whole,articles-as-given,jampack-rest,cross-layers,unspread"); absent for
            other planners.
        quasi_online:
          type: object
          description: >-
            The `quasi-online` planner's arrival decisions; absent for other planners.
          properties:
            decisions:
              type: integer
              description: Arrival decisions taken (one per unit, and one more per bin closed).
            fallbacks:
              type: integer
              description: Of them, taken by the heightmap oracle alone (decision budget out).
            planner_calls:
              type: integer
              description: Plans built by the oracle while searching the policy trees.
            mean_decision_ms:
              type: number
            max_decision_ms:
              type: number
    Plan:
      type: object
      description: The result of a succeeded job.
      required: [planner, units, bins, unpacked, stats]
      properties:
        planner:
          $ref: '#/components/schemas/Planner'
        order_id:
          type: string
        units:
          type: string
          enum: [mm, cm, m, in]
        bins:
          type: array
          items:
            $ref: '#/components/schemas/PlanBin'
        unpacked:
          type: array
          items:
            $ref: '#/components/schemas/Unpacked'
        stats:
          $ref: '#/components/schemas/Stats'
        stability:
          $ref: '#/components/schemas/StabilityReport'
        simulation:
          $ref: '#/components/schemas/Simulation'
    Simulation:
      type: object
      description: >-
        The physics verdict, present when the order asked `options.simulate`: each bin's units
        dropped in `sequence` order into a rigid-body simulation (Bullet), settled, then (with
        `shake_g` > 0) shaken along +x, -x, +y, -y. A unit "moved" when its displacement or
        rotation from the planned pose exceeds the thresholds in `settings`.
      required: [settings, moved_settle, moved_shake, bins]
      properties:
        settings:
          type: object
          required: [shake_g, moved_mm, moved_deg]
          properties:
            shake_g: {type: number, minimum: 0, maximum: 1}
            moved_mm: {type: number}
            moved_deg: {type: number}
        moved_settle:
          type: integer
          minimum: 0
          description: Units that moved in the settle phase, all bins.
        moved_shake:
          type: [integer, 'null']
          minimum: 0
          description: Units that moved under the shake, all bins; null when shake_g is 0.
        simulated_seconds: {type: number, minimum: 0}
        wall_seconds: {type: number, minimum: 0}
        bins:
          type: array
          description: One per plan bin, in the plan's order.
          items:
            type: object
            required: [settle, shake, units]
            properties:
              settle:
                $ref: '#/components/schemas/SimulationPhase'
              shake:
                description: Null when shake_g is 0.
                oneOf:
                  - $ref: '#/components/schemas/SimulationPhase'
                  - type: 'null'
              units:
                type: array
                items:
                  type: object
                  required: [sequence, displacement_mm, rotation_deg]
                  properties:
                    sequence: {type: integer, minimum: 0}
                    displacement_mm: {type: number, minimum: 0}
                    rotation_deg: {type: number, minimum: 0}
                    shake_displacement_mm: {type: [number, 'null']}
                    shake_rotation_deg: {type: [number, 'null']}
    SimulationPhase:
      type: object
      required: [moved, max_displacement_mm, max_rotation_deg]
      properties:
        moved:
          type: array
          description: Sequence numbers of the units that moved.
          items: {type: integer, minimum: 0}
        max_displacement_mm: {type: number, minimum: 0}
        max_rotation_deg: {type: number, minimum: 0}
    StabilityReport:
      type: object
      description: The stability level the plan was made and checked for, and what it cost.
      required: [level, com_margin, friction, lateral_g, lp_solves, lp_ms]
      properties:
        level:
          $ref: '#/components/schemas/StabilityLevel'
        com_margin:
          type: number
          minimum: 0
          description: The margin applied, in millimetres (the order's, rounded up to the tick grid).
        friction:
          type: number
        lateral_g:
          type: number
        lp_solves:
          type: integer
          minimum: 0
          description: Equilibrium linear programs solved while planning.
        lp_ms:
          type: number
          minimum: 0
          description: Time spent in them, milliseconds.

    JobStatus:
      type: string
      enum: [queued, running, succeeded, failed, canceled]
    Timestamp:
      type: [string, 'null']
      format: date-time
      description: RFC 3339 UTC with milliseconds, or null when not yet.
      pattern: '^[0-9]{4}-[0-9]{2}-[0-9]{2}T[0-9]{2}:[0-9]{2}:[0-9]{2}\.[0-9]{3}Z$'
    JobSummary:
      type: object
      description: A job without its result (as listed and as sent in events).
      required:
        [id, kind, status, order_id, progress, attempts, created_at, started_at, finished_at]
      properties:
        id:
          type: string
          description: |
            Unguessable: "j" and 32 hex digits, 128 bits from the operating system's secure random
            source (a job id is a bearer capability). Jobs created before version 2 of the job
            database keep their 24-digit ids.
          pattern: '^j[0-9a-f]{24}([0-9a-f]{8})?$'
        kind:
          type: string
          enum: [pack, execute]
          description: |
            What the job does: `pack` (an order posted to /v1/orders) or `execute` (a plan run
            on a robot cell, `POST /v1/jobs/{id}/executions`).
        status:
          $ref: '#/components/schemas/JobStatus'
        order_id:
          type: [string, 'null']
        progress:
          type: object
          required: [placed, total]
          properties:
            placed:
              type: integer
              minimum: 0
            total:
              type: integer
              minimum: 0
        attempts:
          type: integer
          minimum: 0
          description: Times a worker claimed the job.
        created_at:
          $ref: '#/components/schemas/Timestamp'
        started_at:
          $ref: '#/components/schemas/Timestamp'
        finished_at:
          $ref: '#/components/schemas/Timestamp'
        error:
          type: string
          description: Why a job failed or was canceled.
    Job:
      description: A packing job; `result` is present once it has succeeded.
      allOf:
        - $ref: '#/components/schemas/JobSummary'
        - type: object
          properties:
            result:
              $ref: '#/components/schemas/Plan'
    JobPage:
      type: object
      description: One page of jobs, newest first.
      required: [jobs, next_page_token]
      properties:
        jobs:
          type: array
          maxItems: 100
          items:
            allOf:
              - $ref: '#/components/schemas/JobSummary'
              - type: object
                properties:
                  result:
                    not: {}
                    description: Never present in a list; GET the job for its plan.
        next_page_token:
          type: [string, 'null']
          description: Pass as `page_token` for the next page; null on the last page.

    Health:
      type: object
      required: [status]
      properties:
        status:
          type: string
          const: ok
    Readiness:
      type: object
      required: [status, workers]
      properties:
        status:
          type: string
          const: ready
        workers:
          type: integer
          minimum: 1

    VmacOrderXml:
      type: string
      description: >-
        A VMAC palletizing competition order.xml: Message/PalletInit/Pallets/Pallet (Dimensions
        Length, Width, MaxLoadHeight in mm, MaxLoadWeight in g; Overhang Length, Width) and
        Message/Order/OrderLines/OrderLine* (Article ID, Description, Type, Length >= Width,
        Height in mm, Weight in g, Family; Barcodes/Barcode*, one per box). Bounded like JSON
        orders (body size, units, item lines, string lengths, nesting depth).
      examples:
        - >-
          <Message><PalletInit><Pallets><Pallet><PalletNumber>1</PalletNumber>
          <Dimensions><Length>1200</Length><Width>800</Width><MaxLoadHeight>1000</MaxLoadHeight>
          <MaxLoadWeight>500000</MaxLoadWeight></Dimensions><Overhang><Length>0</Length>
          <Width>0</Width></Overhang></Pallet></Pallets></PalletInit><Order><ID>7</ID>
          <OrderLines><OrderLine><OrderLineNo>1</OrderLineNo><Article><ID>11</ID><Type>1</Type>
          <Length>400</Length><Width>300</Width><Height>200</Height><Weight>5000</Weight>
          <Family>1</Family></Article><Barcodes><Barcode>B-1</Barcode></Barcodes></OrderLine>
          </OrderLines></Order></Message>
    VmacPackListXml:
      type: string
      description: >-
        A VMAC packlist.xml: Response/PackList{OrderID, PackPallets/PackPallet*{PalletNumber,
        Description, Dimensions, Overhang, Packages/Package*{PackSequence, Article, Barcode,
        PlacePosition{X, Y, Z}, Orientation}}}, integers in mm.
    ValidationError:
      type: object
      description: One invalid field.
      required: [pointer, message]
      properties:
        pointer:
          type: string
          description: >-
            RFC 6901 JSON pointer into the body (`/items/0/size/0`), or `/query/<name>`; for an
            order.xml the element's path (`/Message/Order/OrderLines/OrderLine[1]/Article/Length`);
            empty for the whole document.
        message:
          type: string
    Arrival:
      type: object
      description: One unit arriving at the cell.
      required: [sku]
      additionalProperties: false
      properties:
        sku:
          type: string
          description: A sku of the session's catalogue.
        lookahead:
          type: array
          maxItems: 10
          items:
            type: string
          description: >-
            The skus of the next units already known, in arrival order (at most 10; each must
            have a unit left to arrive after this one and the ones before it). Omitted: none.
        arrival:
          type: integer
          minimum: 0
          description: >-
            The index this arrival expects (0 for the first unit placed): makes a retry without
            an Idempotency-Key safe.
      examples:
        - {sku: A, lookahead: [B], arrival: 0}
    SessionPlacement:
      type: object
      description: Where an arriving unit goes (positions and sizes in the catalogue's units).
      required: [bin, sku, position, size, sequence, support, arrival]
      properties:
        bin:
          type: integer
          minimum: 0
          description: The bin's index in the session (0, 1, ... in opening order).
        sku:
          type: string
        position:
          $ref: '#/components/schemas/Position3'
        size:
          $ref: '#/components/schemas/Size3'
        sequence:
          type: integer
          minimum: 0
          description: The unit's place in its bin's sequence, from 0.
        support:
          type: number
          minimum: 0
          maximum: 1
        arrival:
          type: integer
          minimum: 0
          description: The arrival's index in the session (0 first), for retries.
    ArrivalResult:
      type: object
      required: [placement]
      properties:
        placement:
          oneOf:
            - $ref: '#/components/schemas/SessionPlacement'
            - type: 'null'
        reason:
          type: string
          description: 'With `placement null`: why (the open bin has no room; close it).'
      examples:
        - placement: {bin: 0, sku: A, position: [0, 0, 0], size: [10, 10, 5], sequence: 0,
                      support: 1, arrival: 0}
        - placement: null
          reason: >-
            bin 0 has no room for this unit: close it (POST /v1/sessions/{id}/bins/close) and
            post the arrival again
    BinClose:
      type: object
      additionalProperties: false
      properties:
        end_session:
          type: boolean
          default: false
          description: Also close the session (no more arrivals).
    SessionPlan:
      type: object
      description: >-
        The plan so far, in the form of a job's `Plan` (`planner` is `quasi-online`): placed units
        in arrival order, the units still to come in `unpacked` (`not arrived yet`).
      required: [planner, units, bins, unpacked, stats]
      properties:
        planner:
          const: quasi-online
        order_id:
          type: string
        units:
          type: string
          enum: [mm, cm, m, in]
        bins:
          type: array
          items:
            $ref: '#/components/schemas/PlanBin'
        unpacked:
          type: array
          items:
            $ref: '#/components/schemas/Unpacked'
        stats:
          $ref: '#/components/schemas/Stats'
        stability:
          $ref: '#/components/schemas/StabilityReport'
    Six:
      type: array
      description: One value per joint, A1..A6.
      minItems: 6
      maxItems: 6
      items:
        type: number
    Pose:
      type: object
      description: A frame in the world (metres; roll, pitch, yaw in degrees, R = Rz Ry Rx).
      properties:
        position:
          type: array
          minItems: 3
          maxItems: 3
          items:
            type: number
            minimum: -100
            maximum: 100
        rpy_deg:
          type: array
          minItems: 3
          maxItems: 3
          items:
            type: number
            minimum: -360
            maximum: 360
    CellDocument:
      type: object
      description: |
        A robot cell (README "Robot executor"). Without `reference`, `kinematics`, `limits`,
        `pick`, `bin` and `home_deg` are required (a pose's `position` too); the rest default.
        Bounds: links |a1|, |a2|, |b| <= 10 m, c1..c4 in [0, 10] m (c2, c3 > 0); offsets within
        +-360 degrees, signs +-1; joint limits and home within +-720 degrees, lower < upper,
        home inside; speeds in (0, 3600] degrees/s, accelerations in (0, 36000] degrees/s^2;
        heights in [0, 5] m; rate_hz in [10, 1000]; dwells in [0, 10] s; error model sigmas and
        biases within 0.1 m and 30 degrees, drift within 0.01 m per placement; name at most 128
        bytes.
      properties:
        version:
          type: integer
          const: 1
        reference:
          type: string
          enum: [kr120r2500pro, kr150r3100-2]
        name:
          type: string
          maxLength: 128
        base:
          $ref: '#/components/schemas/Pose'
        kinematics:
          type: object
          description: OPW parameters (Brandstoetter et al. 2014), metres and degrees.
          properties:
            a1: {type: number}
            a2: {type: number}
            b: {type: number}
            c1: {type: number}
            c2: {type: number}
            c3: {type: number}
            c4: {type: number}
            offsets_deg:
              $ref: '#/components/schemas/Six'
            signs:
              $ref: '#/components/schemas/Six'
        limits:
          type: object
          properties:
            lower_deg:
              $ref: '#/components/schemas/Six'
            upper_deg:
              $ref: '#/components/schemas/Six'
            max_speed_deg_s:
              $ref: '#/components/schemas/Six'
            max_accel_deg_s2:
              $ref: '#/components/schemas/Six'
        tool:
          $ref: '#/components/schemas/Pose'
        pick:
          $ref: '#/components/schemas/Pose'
        bin:
          description: The plan's bin frame (its back-left-bottom corner), and its walls.
          allOf:
            - $ref: '#/components/schemas/Pose'
            - type: object
              properties:
                walls:
                  type: boolean
                wall_height:
                  type: number
                  minimum: 0
                  maximum: 5
        approach_height:
          type: number
          minimum: 0
          maximum: 5
        safe_height:
          type: number
          minimum: 0
          maximum: 5
        rate_hz:
          type: number
          minimum: 10
          maximum: 1000
          default: 250
        pick_seconds:
          type: number
          minimum: 0
          maximum: 10
        release_seconds:
          type: number
          minimum: 0
          maximum: 10
        home_deg:
          $ref: '#/components/schemas/Six'
        error_model:
          type: object
          description: The simulated arm's placement error (Jampacker paper Eq. 1).
          properties:
            sigma_x: {type: number, minimum: 0, maximum: 0.1}
            sigma_y: {type: number, minimum: 0, maximum: 0.1}
            sigma_yaw_deg: {type: number, minimum: 0, maximum: 30}
            bias_x: {type: number, minimum: -0.1, maximum: 0.1}
            bias_y: {type: number, minimum: -0.1, maximum: 0.1}
            bias_yaw_deg: {type: number, minimum: -30, maximum: 30}
            drift_x: {type: number, minimum: -0.01, maximum: 0.01}
    Cell:
      type: object
      description: A stored cell with the offset its executions learned.
      required: [id, created_at, cell, offset]
      properties:
        id:
          type: string
          pattern: '^c[0-9a-f]{32}$'
        created_at:
          type: string
          format: date-time
        cell:
          $ref: '#/components/schemas/CellDocument'
        offset:
          type: object
          description: Added to every commanded target (metres, degrees); persisted per cell.
          required: [x, y, z, yaw_deg, updated_at, executions]
          properties:
            x: {type: number}
            y: {type: number}
            z: {type: number}
            yaw_deg: {type: number}
            updated_at:
              $ref: '#/components/schemas/Timestamp'
            executions:
              type: integer
              minimum: 0
    CellPage:
      type: object
      description: One page of cells, newest first.
      required: [cells, next_page_token]
      properties:
        cells:
          type: array
          maxItems: 100
          items:
            $ref: '#/components/schemas/Cell'
        next_page_token:
          type: [string, 'null']
    FrmParameters:
      type: object
      description: |
        The fault recovery module (Jampacker paper section V). Fractions of each box dimension:
        `buffer` (default: the order's options.buffer, else 0.1), `tolerance` (default the
        buffer), `threshold` (default 2 x tolerance; >= tolerance).
      properties:
        enabled: {type: boolean, default: true}
        buffer: {type: number, minimum: 0, maximum: 0.5}
        tolerance: {type: number, minimum: 0, maximum: 1}
        threshold: {type: number, minimum: 0, maximum: 2}
        p_ff: {type: number, minimum: 0, maximum: 1, default: 0}
        p_fs: {type: number, minimum: 0, maximum: 1, default: 0.5}
        p_f: {type: number, minimum: 0, maximum: 1, default: 1}
        alpha: {type: number, minimum: 0, maximum: 10, default: 1}
        score_threshold: {type: number, minimum: 0, maximum: 1, default: 0.75}
        window: {type: integer, minimum: 1, maximum: 100, default: 4}
        max_retries: {type: integer, minimum: 0, maximum: 10, default: 3}
        learn_yaw: {type: boolean, default: true}
        retry_negated_error:
          type: boolean
          default: false
          description: |
            false - a retry aims at the target plus the re-learned offset (the negated estimated
            systematic error); true - the last command minus the last error (Algorithm 3).
        offset_estimator:
          type: string
          enum: [filtered, window_mean]
          default: filtered
          description: |
            filtered - every attempt's error in a running mean over offset_memory attempts, a
            change test against the window, shrunk toward zero; window_mean - the paper's negated
            mean of the window's errors on a trigger.
        offset_memory: {type: integer, minimum: 1, maximum: 1000, default: 10}
    ExecutionRequest:
      type: object
      description: What to execute the plan on, and how. Body at most 64 KiB.
      required: [cell]
      properties:
        cell:
          description: A stored cell's id, a reference cell's name, or a cell document.
          oneOf:
            - type: string
              minLength: 1
            - $ref: '#/components/schemas/CellDocument'
        mode:
          type: string
          enum: [simulate, live]
          default: simulate
        options:
          type: object
          properties:
            frm:
              description: '`false` turns the FRM off (the paper''s comparison).'
              oneOf:
                - type: boolean
                - $ref: '#/components/schemas/FrmParameters'
            seed:
              type: integer
              minimum: 0
              maximum: 9007199254740992
              default: 1
            observation_timeout_s:
              type: number
              minimum: 0.001
              maximum: 3600
              default: 60
    ExecutionSummary:
      type: object
      description: An execution's outcome (the `done` event's `summary`, the job's `result`).
      required: [placements, attempts, rectifications, manual_interventions, duration,
                 picks_per_hour, rrt_calls, buffer_consumed, final_offset]
      properties:
        placements: {type: integer, minimum: 0}
        attempts: {type: integer, minimum: 0}
        rectifications:
          type: integer
          minimum: 0
          description: Faulty or fault-safe attempts (the paper's Fig. 6 count).
        manual_interventions: {type: integer, minimum: 0}
        duration:
          type: number
          description: Seconds of planned robot motion.
        picks_per_hour: {type: number}
        rrt_calls: {type: integer, minimum: 0}
        buffer_consumed:
          type: number
          description: Mean fraction of each box's reserved buffer used.
        final_offset:
          $ref: '#/components/schemas/BoxPose'
    Execution:
      description: An execute job; `result` is the summary once it has succeeded.
      allOf:
        - $ref: '#/components/schemas/JobSummary'
        - type: object
          required: [plan_job, cell, mode]
          properties:
            plan_job:
              type: string
            cell:
              type: string
              description: The stored cell's id or the reference cell's name ("" for inline).
            mode:
              type: string
              enum: [simulate, live]
            result:
              $ref: '#/components/schemas/ExecutionSummary'
    BoxPose:
      type: object
      description: A box's base centre in the bin frame (metres) and its yaw about z (degrees).
      required: [x, y, z, yaw_deg]
      properties:
        x: {type: number, minimum: -100, maximum: 100}
        y: {type: number, minimum: -100, maximum: 100}
        z: {type: number, minimum: -100, maximum: 100}
        yaw_deg: {type: number, minimum: -360, maximum: 360}
    TrajectoryEvent:
      type: object
      description: |
        One line of the trajectory stream. Box events carry `bin`, `step` (the placement's
        sequence in its bin), `attempt` (0 first), `item`, `sku`, `unit`; by type: `segment`
        (`segment`: a `TrajectorySegment`), `attempt` (`target`, `command`), `sensed`
        and `placed` (`sensed`), `fault_score` (`assessment` {`state`: fault-free, fault-safe or
        faulty, `score`, `error`}), `retry` (`command`, `assessment`), `offset` (`offset`,
        `message`: the trigger), `observation_awaited` (`commanded`, `timeout_s`), `done`
        (`summary`); `status` lines carry the job's state.
      required: [seq, type]
      properties:
        seq:
          type: integer
          minimum: 1
        type:
          type: string
        segment:
          $ref: '#/components/schemas/TrajectorySegment'
    TrajectorySegment:
      type: object
      description: |
        One stage's joint trajectory. `format` 1 (rest to rest): `knots_deg` joined by
        synchronised trapezoids, stopping at every knot, `durations` and `accel_times` per edge
        (one each for a single-knot dwell). `format` 2 (blended): `points`, breakpoints with
        time since the segment's start, positions and velocities, the acceleration constant
        between consecutive points ((v1 - v0) / (t1 - t0); positions follow as
        q1 = q0 + (v0 + v1)(t1 - t0) / 2); it may start and end moving and then continues the
        segment before it and into the one after it with the same position and velocity.
        Segments of older streams have no `format`: read them as 1. With `?samples=true` both
        carry `rate_hz` and `samples` [{`t` (s since the execution began), `q_deg`}] instead.
        Joint values in the controller's degrees, velocities in degrees per second, times in
        seconds.
      required: [stage, start_time, duration, carrying]
      properties:
        stage:
          type: string
          enum: [pick, lift, transfer, approach, place, release, retreat, regrasp, home]
        start_time: {type: number, minimum: 0}
        duration: {type: number, minimum: 0}
        carrying: {type: boolean}
        format: {type: integer, enum: [1, 2]}
        knots_deg:
          type: array
          minItems: 1
          items: {type: array, minItems: 6, maxItems: 6, items: {type: number}}
        durations:
          type: array
          items: {type: number, minimum: 0}
        accel_times:
          type: array
          items: {type: number, minimum: 0}
        points:
          type: array
          minItems: 2
          items:
            type: object
            required: [t, q_deg, v_deg_s]
            properties:
              t: {type: number, minimum: 0}
              q_deg: {type: array, minItems: 6, maxItems: 6, items: {type: number}}
              v_deg_s: {type: array, minItems: 6, maxItems: 6, items: {type: number}}
        rate_hz: {type: number}
        samples:
          type: array
          items:
            type: object
            required: [t, q_deg]
            properties:
              t: {type: number}
              q_deg: {type: array, minItems: 6, maxItems: 6, items: {type: number}}
    Observation:
      type: object
      description: A placed box's measured pose, for one awaited attempt.
      required: [step, attempt, pose]
      properties:
        bin:
          type: integer
          minimum: 0
          maximum: 1000000
          default: 0
        step:
          type: integer
          minimum: 0
          maximum: 1000000
        attempt:
          type: integer
          minimum: 0
          maximum: 1000000
        pose:
          description: '`null`: the box is not seen (a manual intervention).'
          oneOf:
            - $ref: '#/components/schemas/BoxPose'
            - type: 'null'
    ObservationAccepted:
      type: object
      description: The observation as stored.
      required: [execution, bin, step, attempt, pose]
      properties:
        execution: {type: string}
        bin: {type: integer}
        step: {type: integer}
        attempt: {type: integer}
        pose:
          oneOf:
            - $ref: '#/components/schemas/BoxPose'
            - type: 'null'
    Session:
      type: object
      description: A live-cell session.
      required: [id, state, arrivals, remaining_units, remaining, open_bin, decisions, plan]
      properties:
        id:
          type: string
          pattern: '^s[0-9a-f]{32}$'
        state:
          type: string
          enum: [open, closed]
          description: '`closed`: every unit placed, or `end_session`; no more arrivals.'
        order_id:
          type: string
        created_at_ms:
          type: integer
        updated_at_ms:
          type: integer
        arrivals:
          type: integer
          minimum: 0
          description: Units placed so far.
        remaining_units:
          type: integer
          minimum: 0
        remaining:
          type: array
          description: Per catalogue line, the units still to arrive.
          items:
            type: object
            required: [sku, quantity]
            properties:
              sku:
                type: string
              quantity:
                type: integer
                minimum: 0
        open_bin:
          type: [integer, 'null']
          minimum: 0
          description: The open bin's index; null when none is open (the next arrival opens one).
        decisions:
          type: object
          description: >-
            The committed decisions: how many, how many fell back to the heightmap oracle
            (budget out, or no policy tree), mean and slowest wall time.
          required: [placements, fallbacks, mean_ms, max_ms]
          properties:
            placements:
              type: integer
              minimum: 0
            fallbacks:
              type: integer
              minimum: 0
            mean_ms:
              type: number
              minimum: 0
            max_ms:
              type: number
              minimum: 0
        plan:
          $ref: '#/components/schemas/SessionPlan'
    Problem:
      type: object
      description: RFC 9457 problem details.
      required: [type, title, status]
      properties:
        type:
          type: string
          pattern: '^urn:jampacker:problem:[a-z-]+$'
          enum:
            - urn:jampacker:problem:malformed-json
            - urn:jampacker:problem:malformed-xml
            - urn:jampacker:problem:no-plan
            - urn:jampacker:problem:body-too-large
            - urn:jampacker:problem:unsupported-media-type
            - urn:jampacker:problem:validation
            - urn:jampacker:problem:idempotency-key-reuse
            - urn:jampacker:problem:queue-full
            - urn:jampacker:problem:not-found
            - urn:jampacker:problem:bad-request
            - urn:jampacker:problem:not-cancelable
            - urn:jampacker:problem:not-deletable
            - urn:jampacker:problem:not-ready
            - urn:jampacker:problem:method-not-allowed
            - urn:jampacker:problem:not-implemented
            - urn:jampacker:problem:request-timeout
            - urn:jampacker:problem:too-many-connections
            - urn:jampacker:problem:unavailable
            - urn:jampacker:problem:sessions-full
            - urn:jampacker:problem:session-closed
            - urn:jampacker:problem:catalogue-exhausted
            - urn:jampacker:problem:arrival-mismatch
            - urn:jampacker:problem:no-open-bin
            - urn:jampacker:problem:conflict
            - urn:jampacker:problem:not-live
            - urn:jampacker:problem:not-awaited
            - urn:jampacker:problem:observation-conflict
            - urn:jampacker:problem:cell-in-use
            - urn:jampacker:problem:unauthorized
            - urn:jampacker:problem:forbidden
            - urn:jampacker:problem:rate-limited
        title:
          type: string
          minLength: 1
        status:
          type: integer
          minimum: 400
          maximum: 599
        detail:
          type: string
        instance:
          type: string
        errors:
          type: array
          items:
            $ref: '#/components/schemas/ValidationError'

  examples:
    SessionCatalogue:
      summary: A tote and the two skus that may arrive
      value:
        order_id: CELL-1
        units: cm
        bin: {size: [50, 34, 16], max_weight: 20}
        items:
          - {sku: A, size: [20, 15, 8], weight: 1.2, pick_class: 1, quantity: 2}
          - {sku: B, size: [10, 10, 10], weight: 0.4, pick_class: 3}
        options: {stability: support}
    SmallOrder:
      summary: Three cartons on a pallet
      value:
        order_id: PO-1
        units: mm
        planner: jampack
        bin: {size: [1200, 800, 1000], max_weight: 500}
        items:
          - {sku: A, size: [400, 300, 200], quantity: 3, weight: 4.5, rotation: any}
        options: {min_support: 0.75, keep_order: false}
    QueuedJob:
      summary: A job just accepted
      value:
        id: j0123456789abcdef0123456789abcdef
        kind: pack
        status: queued
        order_id: PO-1
        progress: {placed: 0, total: 3}
        attempts: 0
        created_at: '2026-12-14T04:10:27.123Z'
        started_at: null
        finished_at: null
    RunningJob:
      summary: A running job
      value:
        id: j0123456789abcdef0123456789abcdef
        kind: pack
        status: running
        order_id: PO-1
        progress: {placed: 1, total: 3}
        attempts: 1
        created_at: '2026-12-14T04:10:27.123Z'
        started_at: '2026-12-14T04:10:27.130Z'
        finished_at: null
    CanceledJob:
      summary: A job canceled while queued
      value:
        id: j0123456789abcdef0123456789abcdef
        kind: pack
        status: canceled
        order_id: PO-1
        progress: {placed: 0, total: 3}
        attempts: 0
        created_at: '2026-12-14T04:10:27.123Z'
        started_at: null
        finished_at: '2026-12-14T04:10:28.001Z'
        error: canceled by request
    SucceededJob:
      summary: A finished job with its plan
      value:
        id: j0123456789abcdef0123456789abcdef
        kind: pack
        status: succeeded
        order_id: PO-1
        progress: {placed: 3, total: 3}
        attempts: 1
        created_at: '2026-12-14T04:10:27.123Z'
        started_at: '2026-12-14T04:10:27.130Z'
        finished_at: '2026-12-14T04:10:27.134Z'
        result:
          planner: jampack
          order_id: PO-1
          units: mm
          bins:
            - index: 0
              size: [1200, 800, 1000]
              utilization: 0.075
              weight: 13.5
              cog: [600, 150, 100]
              placements:
                - {sku: A, unit: 0, position: [0, 0, 0], size: [400, 300, 200], sequence: 0, support: 1.0, com_margin: 150, load: 0}
                - {sku: A, unit: 1, position: [400, 0, 0], size: [400, 300, 200], sequence: 1, support: 1.0, com_margin: 150, load: 0}
                - {sku: A, unit: 2, position: [800, 0, 0], size: [400, 300, 200], sequence: 2, support: 1.0, com_margin: 150, load: 0}
          unpacked: []
          stats:
            bins: 1
            units: 3
            placed: 3
            utilization: 0.075
            volume_lower_bound: 1
            top_down_buildable: true
            elapsed_ms: 3
          stability: {level: support, com_margin: 5, friction: 0.5, lateral_g: 0, lp_solves: 0, lp_ms: 0}
    JobPage:
      summary: A page of two jobs with more to come
      value:
        jobs:
          - id: j0123456789abcdef0123456789abcdf0
            kind: pack
            status: queued
            order_id: PO-2
            progress: {placed: 0, total: 5}
            attempts: 0
            created_at: '2026-12-14T04:10:29.000Z'
            started_at: null
            finished_at: null
          - id: j0123456789abcdef0123456789abcdef
            kind: pack
            status: succeeded
            order_id: PO-1
            progress: {placed: 3, total: 3}
            attempts: 1
            created_at: '2026-12-14T04:10:27.123Z'
            started_at: '2026-12-14T04:10:27.130Z'
            finished_at: '2026-12-14T04:10:27.134Z'
        next_page_token: eyJjIjoxNzY1Njg1NDI3MTIzfQ
    MalformedJsonProblem:
      summary: The body is not JSON
      value:
        type: urn:jampacker:problem:malformed-json
        title: Malformed JSON
        status: 400
        detail: 'syntax error at byte 1: unexpected character'
    MalformedXmlProblem:
      summary: The body is not well-formed XML
      value:
        type: urn:jampacker:problem:malformed-xml
        title: Bad Request
        status: 400
        detail: 'line 1: Opening and ending tag mismatch: PalletInit and Message'
    ValidationProblem:
      summary: An invalid order
      value:
        type: urn:jampacker:problem:validation
        title: Invalid order
        status: 422
        detail: '/items/0/size/0: must be > 0'
        errors:
          - {pointer: /items/0/size/0, message: must be > 0}
    IdempotencyKeyReuseProblem:
      summary: The key was used with another body
      value:
        type: urn:jampacker:problem:idempotency-key-reuse
        title: Idempotency-Key reused
        status: 422
        detail: the Idempotency-Key was already used with another body
    BadLimitProblem:
      summary: limit out of range
      value:
        type: urn:jampacker:problem:bad-request
        title: Bad request
        status: 400
        detail: 'limit must be an integer in 1..100'
        errors:
          - {pointer: /query/limit, message: must be an integer in 1..100}
    NotFoundProblem:
      summary: No such job
      value:
        type: urn:jampacker:problem:not-found
        title: Not found
        status: 404
        detail: no job j0123456789abcdef0123456789abcdef
    NotCancelableProblem:
      summary: Already finished
      value:
        type: urn:jampacker:problem:not-cancelable
        title: Not cancelable
        status: 409
        detail: the job has already finished
    NoPlanProblem:
      summary: No plan yet
      value:
        type: urn:jampacker:problem:no-plan
        title: Conflict
        status: 409
        detail: 'job ''j0123456789abcdef0123456789abcdef'' is pack, running: only a succeeded pack job has a pack list'
    NotDeletableProblem:
      summary: Still queued or running
      value:
        type: urn:jampacker:problem:not-deletable
        title: Not deletable
        status: 409
        detail: only finished jobs can be deleted
