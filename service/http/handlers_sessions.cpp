#include "service/http/handlers_sessions.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>
#include <span>
#include <vector>

#include <nlohmann/json.hpp>

#include "api/json_fields.h"
#include "api/json_text.h"
#include "api/order_json.h"
#include "core/check/sequence.h"
#include "core/planners/quasi_online/quasi_online.h"
#include "core/space/support.h"
#include "core/stability/stability_model.h"
#include "service/http/handlers_orders.h"
#include "service/http/json_body.h"
#include "service/http/problem.h"

namespace jp::service {

using nlohmann::json;
using nlohmann::ordered_json;

namespace {

constexpr char kPlannerName[] = "quasi-online";

// One committed unit, as its "place" event says (ticks).
struct Placed {
  std::int64_t seq = 0;  // the event's
  int item = 0;
  int bin = 0;
  Point at;
  Dims size{};
  double support = 1;
  double decision_ms = 0;
  bool fallback = false;
  std::string key;  // Idempotency-Key of the arrival
};

// A session's state as its log says, without a planner: what GET shows and what a replay
// commits.
struct SessionView {
  SessionState state = SessionState::kOpen;
  std::vector<Placed> placed;         // in arrival order
  std::vector<std::int64_t> arrived;  // per item type
  std::vector<int> closed_bins;       // in closing order
  int bins = 0;                       // bins opened (ids 0 .. bins-1)
  std::int64_t last_seq = 0;
  std::optional<int> open_bin() const {
    if (bins == 0 || (!closed_bins.empty() && closed_bins.back() == bins - 1)) return {};
    return bins - 1;
  }
};

}  // namespace

// The planner of one open session and what it has committed. `order` is pinned (the stability
// context and the planner point into its instance).
struct LiveSession {
  std::mutex mu;  // serialises arrivals and bin closes
  api::Order order;
  std::unique_ptr<StabilityContext> stability;
  Params params;
  std::unique_ptr<QuasiOnlinePlanner> planner;
  SessionView view;
  bool broken = false;  // the planner is ahead of the store (a failed write): rebuild
};

std::shared_ptr<LiveSession> LiveSessions::Find(const std::string& id) {
  std::lock_guard<std::mutex> lock(mu_);
  auto it = by_id_.find(id);
  return it == by_id_.end() ? nullptr : it->second;
}

std::shared_ptr<LiveSession> LiveSessions::Adopt(const std::string& id,
                                                 std::shared_ptr<LiveSession> live) {
  std::lock_guard<std::mutex> lock(mu_);
  return by_id_.emplace(id, std::move(live)).first->second;
}

void LiveSessions::Drop(const std::string& id) {
  std::lock_guard<std::mutex> lock(mu_);
  by_id_.erase(id);
}

namespace {

api::OrderLimits SessionOrderLimits(const ServerConfig& config) {
  api::OrderLimits limits;
  limits.max_units = config.max_session_units;
  limits.max_item_types = config.max_session_item_types;
  return limits;
}

Params SessionParams(const api::Order& order) {
  Params params;
  params.heightmap = order.heightmap;
  params.layered = order.layered;
  params.quasi_online = order.quasi_online;  // lookahead: the arrival's own list wins
  return params;
}

json Triple(const std::array<Length, 3>& v) { return json::array({v[0], v[1], v[2]}); }

std::optional<std::array<Length, 3>> ReadTriple(const json& doc, const char* key) {
  auto it = doc.find(key);
  if (it == doc.end() || !it->is_array() || it->size() != 3) return std::nullopt;
  std::array<Length, 3> out{};
  for (int a = 0; a < 3; ++a) {
    if (!(*it)[a].is_number_integer()) return std::nullopt;
    out[a] = (*it)[a].get<Length>();
  }
  return out;
}

std::string PlacePayload(const Placed& p) {
  return json{
      {"bin", p.bin},           {"item", p.item},       {"at", Triple({p.at.x, p.at.y, p.at.z})},
      {"size", Triple(p.size)}, {"support", p.support}, {"decision_ms", p.decision_ms},
      {"fallback", p.fallback}}
      .dump();
}

// Reads the log into a view; kInternal when it is not what this code writes.
Result<SessionView> ReadView(const SessionRecord& record, const api::Order& order) {
  SessionView view;
  view.state = record.state;
  view.last_seq = record.last_seq();
  view.arrived.assign(order.instance.items().size(), 0);
  for (const SessionEvent& e : record.events) {
    json doc = json::parse(e.payload, nullptr, false);
    const Status bad = Status::Internal("session " + record.id + " event " + std::to_string(e.seq) +
                                        " is unreadable");
    if (!doc.is_object() || !doc.contains("bin") || !doc["bin"].is_number_integer()) return bad;
    const int bin = doc["bin"].get<int>();
    if (e.type == "close_bin") {
      if (bin != view.bins - 1 || !view.open_bin()) return bad;
      view.closed_bins.push_back(bin);
      continue;
    }
    Placed p;
    p.seq = e.seq;
    p.bin = bin;
    p.key = e.idempotency_key;
    auto at = ReadTriple(doc, "at");
    auto size = ReadTriple(doc, "size");
    if (!at || !size || !doc.contains("item") || !doc["item"].is_number_integer()) return bad;
    p.item = doc["item"].get<int>();
    if (p.item < 0 || p.item >= static_cast<int>(view.arrived.size())) return bad;
    p.at = {(*at)[0], (*at)[1], (*at)[2]};
    p.size = *size;
    p.support = doc.value("support", 1.0);
    p.decision_ms = doc.value("decision_ms", 0.0);
    p.fallback = doc.value("fallback", false);
    // A unit goes to the open bin, or opens the next one.
    if (view.open_bin() != bin) {
      if (bin != view.bins) return bad;
      ++view.bins;
    }
    ++view.arrived[p.item];
    view.placed.push_back(std::move(p));
  }
  return view;
}

// The order a session was created with (valid then, so valid now; kInternal otherwise). Read
// with the contract's own limits, not the session flags': lowering --max-sessions or the like
// must not make a stored session unreadable.
Result<api::Order> StoredOrder(const SessionRecord& record, const ServerConfig&) {
  api::ValidationErrors errors;
  std::optional<api::Order> order = api::ParseOrder(record.order_json, &errors);
  if (!order) {
    return Status::Internal("session " + record.id +
                            " order no longer parses: " + errors.Summary());
  }
  return std::move(*order);
}

double InUnits(const api::Order& order, Length ticks) {
  return static_cast<double>(ticks) / order.ticks_per_unit;
}

json UnitsTriple(const api::Order& order, const std::array<Length, 3>& v) {
  return json::array({api::JsonNumber(InUnits(order, v[0])), api::JsonNumber(InUnits(order, v[1])),
                      api::JsonNumber(InUnits(order, v[2]))});
}

// The answer's placement: the plan JSON's fields for it, plus the bin and arrival index.
ordered_json PlacementJson(const api::Order& order, const SessionView& view, std::size_t index) {
  const Placed& p = view.placed[index];
  int sequence = 0;
  for (std::size_t k = 0; k < index; ++k) sequence += view.placed[k].bin == p.bin ? 1 : 0;
  return ordered_json{{"bin", p.bin},
                      {"sku", order.instance.items()[p.item].sku},
                      {"position", UnitsTriple(order, {p.at.x, p.at.y, p.at.z})},
                      {"size", UnitsTriple(order, p.size)},
                      {"sequence", sequence},
                      {"support", api::JsonNumber(std::round(p.support * 1e6) / 1e6)},
                      {"arrival", index}};
}

// The plan so far, in the plan document's form: every placed unit (the sequence is the arrival
// order: the cell placed them so) and, as unpacked, the units still to come. Passes the
// checker: every unit fits an empty bin (checked at creation), so the volume bound counts all.
ordered_json PlanSoFar(const api::Order& order, const SessionView& view) {
  const Instance& in = order.instance;
  const StabilityContext stability(in);
  Solution solution;
  solution.bins.resize(view.bins);
  std::vector<std::int64_t> units(in.items().size(), 0);
  for (const Placed& p : view.placed) {
    PackedBin& bin = solution.bins[p.bin];
    Placement placement;
    placement.item = p.item;
    placement.unit = units[p.item]++;
    placement.position = p.at;
    placement.size = p.size;
    placement.sequence = static_cast<int>(bin.placements.size());
    placement.support = p.support;
    bin.placements.push_back(placement);
  }
  Volume volume = 0;
  for (std::size_t i = 0; i < in.items().size(); ++i) {
    volume += VolumeOf(in.items()[i].size) * in.items()[i].quantity;
    const std::int64_t left = in.items()[i].quantity - view.arrived[i];
    if (left > 0) solution.unpacked.push_back({static_cast<int>(i), left, "not arrived yet"});
  }
  solution.volume_lower_bound = VolumeLowerBound(volume, in.bin().size);
  for (PackedBin& bin : solution.bins) {
    SetFinalSupport(bin.placements, DeckOf(in.bin()));
    SetLoadPathFigures(in, stability.masses(), bin);
    solution.top_down_buildable = solution.top_down_buildable && IsTopDownBuildable(bin.placements);
  }
  double decision_ms = 0;
  for (const Placed& p : view.placed) decision_ms += p.decision_ms;
  return api::PlanToJson(order, solution, Planner::kQuasiOnline, decision_ms);
}

ordered_json SessionJson(const std::string& id, const SessionRecord& record,
                         const api::Order& order, const SessionView& view) {
  ordered_json remaining = ordered_json::array();
  std::int64_t left_total = 0;
  for (std::size_t i = 0; i < order.instance.items().size(); ++i) {
    const std::int64_t left = order.instance.items()[i].quantity - view.arrived[i];
    left_total += left;
    remaining.push_back({{"sku", order.instance.items()[i].sku}, {"quantity", left}});
  }
  std::int64_t fallbacks = 0;
  double total_ms = 0, max_ms = 0;
  for (const Placed& p : view.placed) {
    fallbacks += p.fallback ? 1 : 0;
    total_ms += p.decision_ms;
    max_ms = std::max(max_ms, p.decision_ms);
  }
  const std::int64_t decisions = static_cast<std::int64_t>(view.placed.size());
  std::optional<int> open = view.open_bin();
  return {{"id", id},
          {"state", SessionStateName(view.state)},
          {"order_id", order.order_id},
          {"created_at_ms", record.created_at_ms},
          {"updated_at_ms", record.updated_at_ms},
          {"arrivals", decisions},
          {"remaining_units", left_total},
          {"remaining", std::move(remaining)},
          {"open_bin", open ? json(*open) : json(nullptr)},
          {"decisions",
           {{"placements", decisions},
            {"fallbacks", fallbacks},
            {"mean_ms",
             api::JsonNumber(decisions ? std::round(total_ms / decisions * 1000) / 1000 : 0.0)},
            {"max_ms", api::JsonNumber(std::round(max_ms * 1000) / 1000)}}},
          {"plan", PlanSoFar(order, view)}};
}

HttpResponse SessionResponse(int status, const std::string& id, const SessionRecord& record,
                             const api::Order& order, const SessionView& view) {
  HttpResponse res = JsonResponse(status, SessionJson(id, record, order, view).dump());
  res.SetHeader("Location", "/v1/sessions/" + id);
  return res;
}

HttpResponse SessionStoreProblem(const Status& status, const std::string& id) {
  switch (status.code()) {
    case StatusCode::kNotFound: return NoSessionProblem(id);
    case StatusCode::kFailedPrecondition:
      return Problem(409, "session-closed", "session " + Echo(id) + " is closed");
    case StatusCode::kAlreadyExists:
      // Another process appended first (replicas on one store): the cell retries.
      return Problem(409, "conflict", "session " + Echo(id) + " changed meanwhile; retry");
    default: return StoreErrorProblem(status);
  }
}

HttpResponse Conflict(const std::string& slug, const std::string& pointer,
                      const std::string& message) {
  return Problem(409, slug, message, {{pointer, message}});
}

// The catalogue line of `sku` (skus are unique in a session), or -1.
int ItemOf(const api::Order& order, const std::string& sku) {
  const auto& items = order.instance.items();
  for (std::size_t i = 0; i < items.size(); ++i) {
    if (items[i].sku == sku) return static_cast<int>(i);
  }
  return -1;
}

// Rebuilds the live session from the store: the log replayed into a fresh planner with Commit.
Result<std::shared_ptr<LiveSession>> Rebuild(const HandlerContext& ctx, const std::string& id) {
  Result<SessionRecord> record = ctx.sessions->Get(id);
  if (!record.ok()) return record.status();
  auto live = std::make_shared<LiveSession>();
  Result<api::Order> order = StoredOrder(*record, *ctx.config);
  if (!order.ok()) return order.status();
  live->order = std::move(*order);
  Result<SessionView> view = ReadView(*record, live->order);
  if (!view.ok()) return view.status();
  live->view = std::move(*view);
  live->stability = std::make_unique<StabilityContext>(live->order.instance);
  live->params = SessionParams(live->order);
  live->planner = MakeQuasiOnline(*live->stability, live->params);
  const auto& items = live->order.instance.items();
  std::size_t next_close = 0;
  int opened = 0;
  // Events in log order: units and closes interleave as they happened.
  for (const SessionEvent& e : record->events) {
    if (e.type == "close_bin") {
      live->planner->CloseBin(live->view.closed_bins[next_close++]);
      continue;
    }
    auto it = std::find_if(live->view.placed.begin(), live->view.placed.end(),
                           [&](const Placed& p) { return p.seq == e.seq; });
    if (it->bin >= opened) opened = live->planner->OpenBin() + 1;
    live->planner->Commit(items[it->item], {it->bin, it->at, it->size, it->support});
  }
  // Two requests may rebuild at once: the first to arrive is the one both use.
  if (live->view.state == SessionState::kOpen) return ctx.live_sessions->Adopt(id, live);
  return live;
}

// The server's live session `id`, rebuilt from the store when it has none.
Result<std::shared_ptr<LiveSession>> FindOrRebuild(const HandlerContext& ctx,
                                                   const std::string& id) {
  if (std::shared_ptr<LiveSession> live = ctx.live_sessions->Find(id)) return live;
  return Rebuild(ctx, id);
}

// A store write failed after the live planner committed: drop it, so that the next request
// starts over from the store (caller holds the session's lock).
HttpResponse RestoreBroken(const HandlerContext& ctx, const std::string& id) {
  ctx.live_sessions->Drop(id);
  return Problem(503, "unavailable", "session " + Echo(id) + " is being restored; retry");
}

}  // namespace

HttpResponse HandleCreateSession(const HandlerContext& ctx, const HttpRequest& request) {
  if (!IsJsonMediaType(request.Header("Content-Type"))) {
    return Problem(415, "unsupported-media-type", "Content-Type must be application/json");
  }
  if (request.body.size() > kMaxSessionBodyBytes) {
    return Problem(413, "body-too-large",
                   "a session body is at most " + std::to_string(kMaxSessionBodyBytes) + " bytes");
  }
  api::ValidationErrors errors;
  const api::OrderLimits limits = SessionOrderLimits(*ctx.config);
  std::optional<json> doc = api::ParseJsonText(request.body, limits.max_depth, &errors);
  if (!doc) {
    if (errors.syntax) return Problem(400, "malformed-json", errors.Summary());
    return Problem(422, "validation", "the session is invalid", errors.errors);
  }
  // Sessions always decide with the quasi-online policy; the rest is the order contract.
  if (doc->is_object() && doc->contains("planner")) {
    if ((*doc)["planner"] != kPlannerName) {
      return InvalidField("/planner",
                          "a session always uses the quasi-online planner: omit it or say "
                          "\"quasi-online\"");
    }
    doc->erase("planner");
  }
  std::optional<api::Order> order = api::ParseOrder(*doc, &errors, limits);
  if (!order) return Problem(422, "validation", "the session is invalid", errors.errors);
  if (order->simulate) return InvalidField("/options/simulate", "is not offered for sessions");
  const Instance& in = order->instance;
  // The quasi-online policy neither reserves a buffer nor asks a cell's reach yet: refuse both
  // rather than accept and ignore them.
  if (in.options().buffer > 0) {
    return InvalidField("/options/buffer",
                        "is not offered for sessions (the quasi-online planner "
                        "does not reserve a buffer yet)");
  }
  if (!order->cell.empty()) {
    return InvalidField("/options/cell",
                        "is not offered for sessions (the quasi-online planner "
                        "does not filter by a cell's reach yet)");
  }
  if (in.bin().cog_window) {
    return InvalidField("/bin/cog_window",
                        "is not offered for sessions (a placed unit cannot be taken back)");
  }
  const auto& items = in.items();
  for (std::size_t i = 0; i < items.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      if (items[j].sku == items[i].sku) {
        return InvalidField("/items/" + std::to_string(i) + "/sku",
                            "must be unique in a session's catalogue (an arrival names its sku)");
      }
    }
  }
  // Reject at creation what no arrival could ever place: a unit that fits no allowed
  // orientation in an empty bin (or is too heavy, or cannot stand alone there at the order's
  // stability level), as the session's own oracle judges it.
  const StabilityContext stability(in);
  for (std::size_t i = 0; i < items.size(); ++i) {
    const std::string at = "/items/" + std::to_string(i);
    if (items[i].weight > in.bin().max_weight) {
      return InvalidField(at + "/weight",
                          "is over the bin's max_weight: no arrival could be placed");
    }
    std::unique_ptr<OnlinePlanner> probe = MakeHeightmapOnline(stability, order->heightmap);
    probe->OpenBin();
    if (!probe->Propose(items[i], {}, {})) {
      return InvalidField(at + "/size",
                          "fits no allowed orientation in an empty bin (at the order's stability "
                          "level): no arrival could be placed");
    }
  }
  std::string stored = doc->dump(-1, ' ', false, json::error_handler_t::replace);
  Result<SessionRecord> record = ctx.sessions->Create(
      stored, ctx.env->NowMs(), ctx.config->max_sessions, request.caller.owner);
  if (!record.ok()) {
    if (record.status().code() == StatusCode::kResourceExhausted) {
      HttpResponse res =
          Problem(503, "sessions-full", record.status().message() + "; close or delete one");
      res.SetHeader("Retry-After", "1");
      return res;
    }
    return StoreErrorProblem(record.status());
  }
  SessionView view;
  view.arrived.assign(items.size(), 0);
  return SessionResponse(201, record->id, *record, *order, view);
}

HttpResponse HandleGetSession(const HandlerContext& ctx, const std::string& id) {
  Result<SessionRecord> record = ctx.sessions->Get(id);
  if (!record.ok()) return SessionStoreProblem(record.status(), id);
  Result<api::Order> order = StoredOrder(*record, *ctx.config);
  if (!order.ok()) return StoreErrorProblem(order.status());
  Result<SessionView> view = ReadView(*record, *order);
  if (!view.ok()) return StoreErrorProblem(view.status());
  return SessionResponse(200, id, *record, *order, *view);
}

HttpResponse HandleDeleteSession(const HandlerContext& ctx, const std::string& id) {
  std::shared_ptr<LiveSession> live = ctx.live_sessions->Find(id);
  // Wait for an arrival in flight, so its answer and the deletion do not cross.
  std::unique_lock<std::mutex> lock;
  if (live) lock = std::unique_lock<std::mutex>(live->mu);
  Status s = ctx.sessions->Delete(id);
  ctx.live_sessions->Drop(id);
  if (!s.ok()) return SessionStoreProblem(s, id);
  HttpResponse res;
  res.status = 204;
  return res;
}

HttpResponse HandleSessionArrival(const HandlerContext& ctx, const HttpRequest& request,
                                  const std::string& id) {
  HttpResponse problem;
  if (request.body.empty()) return InvalidField("/sku", "is required");
  std::optional<json> body = ReadJsonObjectBody(request, kMaxArrivalBodyBytes, 8, true, &problem);
  if (!body) return problem;
  std::string key;
  if (request.HasHeader("Idempotency-Key")) {
    key = std::string(request.Header("Idempotency-Key"));
    if (!IsValidIdempotencyKey(key)) {
      return Problem(400, "bad-request",
                     "Idempotency-Key must be 1 to 255 printable ASCII characters",
                     {{"/headers/Idempotency-Key", "1 to 255 printable ASCII characters"}});
    }
  }
  for (const auto& [name, value] : body->items()) {
    if (name != "sku" && name != "lookahead" && name != "arrival") {
      return InvalidField("/" + api::PointerToken(name), "is not a field of an arrival");
    }
  }
  auto sku_it = body->find("sku");
  if (sku_it == body->end()) return InvalidField("/sku", "is required");
  if (!sku_it->is_string()) return InvalidField("/sku", "must be a string");
  const std::string sku = sku_it->get<std::string>();
  std::optional<std::int64_t> expected;
  if (auto it = body->find("arrival"); it != body->end()) {
    if (!it->is_number_integer() || it->get<std::int64_t>() < 0) {
      return InvalidField("/arrival", "must be an integer >= 0 (the arrival's index, 0 first)");
    }
    expected = it->get<std::int64_t>();
  }
  std::vector<std::string> lookahead;
  if (auto it = body->find("lookahead"); it != body->end()) {
    if (!it->is_array()) return InvalidField("/lookahead", "must be an array of skus");
    if (static_cast<int>(it->size()) > kMaxQuasiOnlineLookahead) {
      return InvalidField(
          "/lookahead", "must hold at most " + std::to_string(kMaxQuasiOnlineLookahead) + " skus");
    }
    for (std::size_t k = 0; k < it->size(); ++k) {
      if (!(*it)[k].is_string()) {
        return InvalidField("/lookahead/" + std::to_string(k), "must be a string (a sku)");
      }
      lookahead.push_back((*it)[k].get<std::string>());
    }
  }

  Result<std::shared_ptr<LiveSession>> found = FindOrRebuild(ctx, id);
  if (!found.ok()) return SessionStoreProblem(found.status(), id);
  const std::shared_ptr<LiveSession> live = std::move(*found);
  std::lock_guard<std::mutex> lock(live->mu);
  if (live->broken) return RestoreBroken(ctx, id);
  SessionView& view = live->view;
  const api::Order& order = live->order;
  const std::int64_t next = static_cast<std::int64_t>(view.placed.size());

  // Retries: the same Idempotency-Key or arrival index gets the committed answer again.
  std::optional<std::size_t> replay;
  if (!key.empty()) {
    for (std::size_t k = 0; k < view.placed.size(); ++k) {
      if (view.placed[k].key == key) replay = k;
    }
  }
  if (!replay && expected && *expected < next) replay = static_cast<std::size_t>(*expected);
  if (replay) {
    const Placed& p = view.placed[*replay];
    if (order.instance.items()[p.item].sku != sku) {
      return Conflict("arrival-mismatch", "/sku",
                      "arrival " + std::to_string(*replay) + " was a unit of sku '" +
                          Echo(order.instance.items()[p.item].sku) + "', not '" + Echo(sku) + "'");
    }
    if (expected && *expected != static_cast<std::int64_t>(*replay)) {
      return Conflict("arrival-mismatch", "/arrival",
                      "this Idempotency-Key answered arrival " + std::to_string(*replay));
    }
    if (!key.empty() && !p.key.empty() && p.key != key) {
      return Conflict("arrival-mismatch", "/headers/Idempotency-Key",
                      "arrival " + std::to_string(*replay) + " was posted with another key");
    }
    HttpResponse res =
        JsonResponse(200, ordered_json{{"placement", PlacementJson(order, view, *replay)}}.dump());
    res.SetHeader("Idempotency-Replayed", "true");
    return res;
  }
  if (expected && *expected > next) {
    return Conflict("arrival-mismatch", "/arrival",
                    "the session's next arrival is " + std::to_string(next) + ", not " +
                        std::to_string(*expected));
  }
  if (view.state != SessionState::kOpen) {
    return Problem(409, "session-closed", "session " + Echo(id) + " is closed: no more arrivals");
  }
  const auto& items = order.instance.items();
  const int item = ItemOf(order, sku);
  if (item < 0)
    return InvalidField("/sku", "'" + Echo(sku) + "' is not in the session's catalogue");
  std::vector<std::int64_t> left(items.size());
  for (std::size_t i = 0; i < items.size(); ++i) left[i] = items[i].quantity - view.arrived[i];
  if (left[item] <= 0) {
    return Conflict("catalogue-exhausted", "/sku",
                    "all " + std::to_string(items[item].quantity) + " units of sku '" + Echo(sku) +
                        "' have arrived");
  }
  --left[item];
  // Not yet arrived: the catalogue less what has arrived and this unit; the lookahead's units
  // are among them (as the offline driver, pack_quasi_online.cpp, passes them).
  std::vector<ItemType> to_come;
  for (std::size_t i = 0; i < items.size(); ++i) {
    if (left[i] <= 0) continue;
    to_come.push_back(items[i]);
    to_come.back().quantity = left[i];
  }
  std::vector<ItemType> known;  // copies: quantity 1 each
  for (std::size_t k = 0; k < lookahead.size(); ++k) {
    const std::string at = "/lookahead/" + std::to_string(k);
    const int next_item = ItemOf(order, lookahead[k]);
    if (next_item < 0) {
      return InvalidField(at, "'" + Echo(lookahead[k]) + "' is not in the session's catalogue");
    }
    if (left[next_item] <= 0) {
      return InvalidField(at, "no unit of sku '" + Echo(lookahead[k]) + "' is left to arrive");
    }
    --left[next_item];  // counts what the lookahead announces, to bound it
    known.push_back(items[next_item]);
    known.back().quantity = 1;
  }

  std::optional<int> open = view.open_bin();
  if (!open) open = live->planner->OpenBin();
  const QuasiOnlineStats before = live->planner->Stats();
  const auto start = std::chrono::steady_clock::now();
  std::optional<OnlinePlacement> proposal = live->planner->Propose(
      items[item], std::span<const ItemType>(known), std::span<const ItemType>(to_come));
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  if (!view.open_bin()) {
    // A fresh bin: planners open bins only for a placement, so the view opens it with the
    // first unit (the creation check guarantees every unit fits an empty bin).
    if (!proposal) {
      live->broken = true;
      return Problem(500, "internal", "a unit that fits an empty bin found no place in one");
    }
    ++view.bins;
  }
  if (!proposal) {
    json reason = "bin " + std::to_string(*open) +
                  " has no room for this unit: close it (POST /v1/sessions/" + id +
                  "/bins/close) and post the arrival again";
    return JsonResponse(200, ordered_json{{"placement", nullptr}, {"reason", reason}}.dump());
  }
  Placed placed;
  placed.seq = view.last_seq + 1;
  placed.item = item;
  placed.bin = proposal->bin;
  placed.at = proposal->at;
  placed.size = proposal->size;
  placed.support = proposal->support;
  placed.decision_ms = ms;
  placed.fallback = live->planner->Stats().fallbacks > before.fallbacks;
  placed.key = key;
  live->planner->Commit(items[item], *proposal);

  SessionEvent event{placed.seq, "place", PlacePayload(placed), key, ctx.env->NowMs()};
  std::int64_t units_left = 0;
  for (std::size_t i = 0; i < items.size(); ++i) units_left += items[i].quantity - view.arrived[i];
  const bool last = units_left == 1;  // this unit is the catalogue's last
  Status s = ctx.sessions->Append(id, event, last);
  if (!s.ok()) {
    live->broken = true;
    ctx.live_sessions->Drop(id);
    return SessionStoreProblem(s, id);
  }
  view.last_seq = placed.seq;
  ++view.arrived[item];
  view.placed.push_back(std::move(placed));
  HttpResponse res = JsonResponse(
      200, ordered_json{{"placement", PlacementJson(order, view, view.placed.size() - 1)}}.dump());
  if (last) {
    view.state = SessionState::kClosed;
    ctx.live_sessions->Drop(id);
  }
  return res;
}

HttpResponse HandleCloseSessionBin(const HandlerContext& ctx, const HttpRequest& request,
                                   const std::string& id) {
  HttpResponse problem;
  std::optional<json> body = ReadJsonObjectBody(request, kMaxArrivalBodyBytes, 8, true, &problem);
  if (!body) return problem;
  bool end_session = false;
  for (const auto& [name, value] : body->items()) {
    if (name != "end_session") {
      return InvalidField("/" + api::PointerToken(name), "is not a field of a bin close");
    }
    if (!value.is_boolean()) return InvalidField("/end_session", "must be a boolean");
    end_session = value.get<bool>();
  }
  Result<std::shared_ptr<LiveSession>> found = FindOrRebuild(ctx, id);
  if (!found.ok()) return SessionStoreProblem(found.status(), id);
  const std::shared_ptr<LiveSession> live = std::move(*found);
  std::lock_guard<std::mutex> lock(live->mu);
  if (live->broken) return RestoreBroken(ctx, id);
  SessionView& view = live->view;
  if (view.state != SessionState::kOpen) {
    return Problem(409, "session-closed", "session " + Echo(id) + " is closed");
  }
  std::optional<int> open = view.open_bin();
  if (open) {
    SessionEvent event{view.last_seq + 1, "close_bin", json{{"bin", *open}}.dump(), "",
                       ctx.env->NowMs()};
    Status s = ctx.sessions->Append(id, event, end_session);
    if (!s.ok()) {
      ctx.live_sessions->Drop(id);
      return SessionStoreProblem(s, id);
    }
    live->planner->CloseBin(*open);
    view.closed_bins.push_back(*open);
    view.last_seq = event.seq;
  } else if (end_session) {
    Status s = ctx.sessions->Close(id, ctx.env->NowMs());
    if (!s.ok()) return SessionStoreProblem(s, id);
  } else {
    return Problem(409, "no-open-bin",
                   "session " + Echo(id) + " has no open bin (the next arrival opens one)");
  }
  if (end_session) {
    view.state = SessionState::kClosed;
    ctx.live_sessions->Drop(id);
  }
  Result<SessionRecord> record = ctx.sessions->Get(id);
  if (!record.ok()) return SessionStoreProblem(record.status(), id);
  return SessionResponse(200, id, *record, live->order, view);
}

}  // namespace jp::service
