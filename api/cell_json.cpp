#include "api/cell_json.h"

#include <cmath>
#include <numbers>

#include "api/json_fields.h"
#include "api/json_text.h"
#include "executor/cell/reference_cells.h"

namespace jp::api {

using nlohmann::json;
using nlohmann::ordered_json;

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr int kMaxCellErrors = 100;

std::string Range(double lo, double hi, const char* unit) {
  return "must be a number in [" + FormatNumber(lo) + ", " + FormatNumber(hi) + "]" + unit;
}

// Reads the members of one cell document into `cell`, which holds the starting values (a
// reference cell's or exec::Cell's defaults). `complete`: no reference, so a block's members
// are required where the header says so.
class CellReader {
 public:
  CellReader(FieldReader& r, bool complete) : r_(r), complete_(complete) {}

  // A number member in [lo, hi] (pointer at/key), scaled by `scale` into *out when present.
  void Number(const json& obj, const char* key, const std::string& at, double lo, double hi,
              const char* unit, double scale, double* out, bool required = false) {
    const json* v = r_.Member(obj, key, at + "/" + key, required && complete_);
    if (!v) return;
    std::optional<double> n = r_.NumberIn(*v, at + "/" + key, lo, hi, Range(lo, hi, unit));
    if (n) *out = *n * scale;
  }

  // An array of 6 numbers in [lo, hi], scaled.
  bool Six(const json& obj, const char* key, const std::string& at, double lo, double hi,
           const char* unit, double scale, exec::Joints* out, bool required) {
    const std::string p = at + "/" + key;
    const json* v = r_.Member(obj, key, p, required && complete_);
    if (!v) return false;
    if (!v->is_array() || v->size() != 6) {
      r_.Fail(p, "must be an array of 6 numbers");
      return false;
    }
    bool ok = true;
    for (int i = 0; i < 6; ++i) {
      const std::string pi = p + "/" + std::to_string(i);
      std::optional<double> n = r_.NumberIn((*v)[i], pi, lo, hi, Range(lo, hi, unit));
      if (n) (*out)[i] = *n * scale;
      ok = ok && n.has_value();
    }
    return ok;
  }

  // {"position": [x, y, z], "rpy_deg": [r, p, y]}; position required in a complete document.
  void Pose(const json& obj, const char* key, const std::string& at, Eigen::Isometry3d* out,
            bool required) {
    const std::string p = at + key;
    const json* v = r_.Member(obj, key, p, required && complete_);
    if (!v || !r_.Object(*v, p)) return;
    Eigen::Vector3d position = out->translation();
    Eigen::Vector3d rpy = RpyOf(out->linear());
    const double m = kCellBounds.max_position_m;
    const double a = kCellBounds.max_angle_deg;
    Triple(*v, "position", p, -m, m, " m", 1.0, &position, complete_);
    Triple(*v, "rpy_deg", p, -a, a, " degrees", kDeg, &rpy, false);
    *out = FromRpy(position, rpy);
  }

  static Eigen::Vector3d RpyOf(const Eigen::Matrix3d& r) {
    // ZYX: pitch in [-90, 90] degrees; roll and yaw in (-180, 180].
    const double pitch = std::asin(std::clamp(-r(2, 0), -1.0, 1.0));
    return {std::atan2(r(2, 1), r(2, 2)), pitch, std::atan2(r(1, 0), r(0, 0))};
  }
  static Eigen::Isometry3d FromRpy(const Eigen::Vector3d& position, const Eigen::Vector3d& rpy) {
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.linear() = (Eigen::AngleAxisd(rpy[2], Eigen::Vector3d::UnitZ()) *
                     Eigen::AngleAxisd(rpy[1], Eigen::Vector3d::UnitY()) *
                     Eigen::AngleAxisd(rpy[0], Eigen::Vector3d::UnitX()))
                        .toRotationMatrix();
    pose.translation() = position;
    return pose;
  }

  FieldReader& r() { return r_; }
  bool complete() const { return complete_; }

 private:
  void Triple(const json& obj, const char* key, const std::string& at, double lo, double hi,
              const char* unit, double scale, Eigen::Vector3d* out, bool required) {
    const std::string p = at + "/" + key;
    const json* v = r_.Member(obj, key, p, required);
    if (!v) return;
    if (!v->is_array() || v->size() != 3) {
      r_.Fail(p, "must be an array of 3 numbers");
      return;
    }
    for (int i = 0; i < 3; ++i) {
      const std::string pi = p + "/" + std::to_string(i);
      std::optional<double> n = r_.NumberIn((*v)[i], pi, lo, hi, Range(lo, hi, unit));
      if (n) (*out)[i] = *n * scale;
    }
  }

  FieldReader& r_;
  bool complete_;
};

void ReadKinematics(CellReader& c, const json& doc, exec::OpwParams* k) {
  const char* at = "/kinematics";
  const json* v = c.r().Member(doc, "kinematics", at, c.complete());
  if (!v || !c.r().Object(*v, at)) return;
  const double l = kCellBounds.max_link_m;
  c.Number(*v, "a1", at, -l, l, " m", 1, &k->a1, true);
  c.Number(*v, "a2", at, -l, l, " m", 1, &k->a2, true);
  c.Number(*v, "b", at, -l, l, " m", 1, &k->b, true);
  c.Number(*v, "c1", at, 0, l, " m", 1, &k->c1, true);
  c.Number(*v, "c2", at, 0, l, " m", 1, &k->c2, true);
  c.Number(*v, "c3", at, 0, l, " m", 1, &k->c3, true);
  c.Number(*v, "c4", at, 0, l, " m", 1, &k->c4, true);
  for (const char* key : {"c2", "c3"}) {
    const double value = key[1] == '2' ? k->c2 : k->c3;
    if (v->contains(key) && (*v)[key].is_number() && value <= 0) {
      c.r().Fail(std::string(at) + "/" + key, "must be > 0 (a link length)");
    }
  }
  const double a = kCellBounds.max_angle_deg;
  c.Six(*v, "offsets_deg", at, -a, a, " degrees", kDeg, &k->offsets, false);
  exec::Joints signs{};
  for (int i = 0; i < 6; ++i) signs[i] = k->signs[i];
  if (c.Six(*v, "signs", at, -1, 1, "", 1, &signs, false)) {
    for (int i = 0; i < 6; ++i) {
      if (signs[i] != 1 && signs[i] != -1) {
        c.r().Fail(std::string(at) + "/signs/" + std::to_string(i), "must be 1 or -1");
      } else {
        k->signs[i] = static_cast<int>(signs[i]);
      }
    }
  }
}

void ReadLimits(CellReader& c, const json& doc, exec::JointLimits* lim) {
  const char* at = "/limits";
  const json* v = c.r().Member(doc, "limits", at, c.complete());
  if (!v || !c.r().Object(*v, at)) return;
  const double j = kCellBounds.max_joint_deg;
  c.Six(*v, "lower_deg", at, -j, j, " degrees", kDeg, &lim->lower, true);
  c.Six(*v, "upper_deg", at, -j, j, " degrees", kDeg, &lim->upper, true);
  // Speeds and accelerations must be > 0: the lower bound is checked below.
  c.Six(*v, "max_speed_deg_s", at, 0, kCellBounds.max_speed_deg_s, " degrees/s", kDeg,
        &lim->max_speed, true);
  c.Six(*v, "max_accel_deg_s2", at, 0, kCellBounds.max_accel_deg_s2, " degrees/s^2", kDeg,
        &lim->max_accel, true);
}

void ReadErrorModel(CellReader& c, const json& doc, exec::ErrorModel* e) {
  const char* at = "/error_model";
  const json* v = c.r().Member(doc, "error_model", at, false);
  if (!v || !c.r().Object(*v, at)) return;
  const double s = kCellBounds.max_sigma_m, d = kCellBounds.max_sigma_deg;
  const double drift = kCellBounds.max_drift_m;
  c.Number(*v, "sigma_x", at, 0, s, " m", 1, &e->sigma_x);
  c.Number(*v, "sigma_y", at, 0, s, " m", 1, &e->sigma_y);
  c.Number(*v, "sigma_yaw_deg", at, 0, d, " degrees", kDeg, &e->sigma_yaw);
  c.Number(*v, "bias_x", at, -s, s, " m", 1, &e->bias_x);
  c.Number(*v, "bias_y", at, -s, s, " m", 1, &e->bias_y);
  c.Number(*v, "bias_yaw_deg", at, -d, d, " degrees", kDeg, &e->bias_yaw);
  c.Number(*v, "drift_x", at, -drift, drift, " m per placement", 1, &e->drift_x);
}

// Checks across fields, once each has been read.
void CheckConsistency(FieldReader& r, const exec::Cell& cell) {
  for (int i = 0; i < 6; ++i) {
    const std::string n = std::to_string(i);
    if (!(cell.limits.lower[i] < cell.limits.upper[i])) {
      r.Fail("/limits/upper_deg/" + n, "must be greater than lower_deg/" + n);
    }
    if (!(cell.limits.max_speed[i] > 0)) r.Fail("/limits/max_speed_deg_s/" + n, "must be > 0");
    if (!(cell.limits.max_accel[i] > 0)) r.Fail("/limits/max_accel_deg_s2/" + n, "must be > 0");
    if (cell.home[i] < cell.limits.lower[i] - 1e-12 ||
        cell.home[i] > cell.limits.upper[i] + 1e-12) {
      r.Fail("/home_deg/" + n, "must lie within the joint limits");
    }
  }
  if (cell.bin_walls && !(cell.wall_height > 0)) {
    r.Fail("/bin/wall_height", "must be > 0 when the bin has walls");
  }
}

}  // namespace

std::optional<exec::Cell> ParseCell(const json& doc, ValidationErrors* errors) {
  *errors = {};
  FieldReader r(errors, kMaxCellErrors);
  if (!r.Object(doc, "")) return std::nullopt;
  exec::Cell cell;
  bool complete = true;
  if (const json* v = r.Member(doc, "version", "/version", false)) {
    if (!v->is_number_integer() || v->get<std::int64_t>() != exec::Cell::kVersion) {
      r.Fail("/version", "must be 1 (the only cell document version)");
    }
  }
  if (const json* v = r.Member(doc, "reference", "/reference", false)) {
    std::string names;
    for (const std::string& n : exec::ReferenceCellNames())
      names += (names.empty() ? "" : ", ") + n;
    std::optional<exec::Cell> ref;
    if (v->is_string()) ref = exec::ReferenceCell(v->get<std::string>());
    if (!ref) {
      r.Fail("/reference", "must be one of " + names);
      r.Finish();
      return std::nullopt;
    }
    cell = *ref;
    complete = false;
  }
  CellReader c(r, complete);
  if (const json* v = r.Member(doc, "name", "/name", false)) {
    if (auto name = r.Text(*v, "/name", kCellBounds.max_name_bytes, false)) cell.name = *name;
  }
  c.Pose(doc, "base", "/", &cell.base, false);
  ReadKinematics(c, doc, &cell.kinematics);
  ReadLimits(c, doc, &cell.limits);
  c.Pose(doc, "tool", "/", &cell.tool, false);
  c.Pose(doc, "pick", "/", &cell.pick, true);
  c.Pose(doc, "bin", "/", &cell.bin, true);
  if (const json* bin = doc.find("bin") != doc.end() ? &doc["bin"] : nullptr;
      bin && bin->is_object()) {
    if (const json* w = r.Member(*bin, "walls", "/bin/walls", false)) {
      if (auto b = r.Bool(*w, "/bin/walls")) cell.bin_walls = *b;
    }
    c.Number(*bin, "wall_height", "/bin", 0, kCellBounds.max_height_m, " m", 1, &cell.wall_height);
  }
  const double h = kCellBounds.max_height_m;
  c.Number(doc, "approach_height", "", 0, h, " m", 1, &cell.approach_height);
  c.Number(doc, "safe_height", "", 0, h, " m", 1, &cell.safe_height);
  c.Number(doc, "rate_hz", "", kCellBounds.min_rate_hz, kCellBounds.max_rate_hz, " Hz", 1,
           &cell.rate_hz);
  c.Number(doc, "pick_seconds", "", 0, kCellBounds.max_dwell_s, " s", 1, &cell.pick_seconds);
  c.Number(doc, "release_seconds", "", 0, kCellBounds.max_dwell_s, " s", 1, &cell.release_seconds);
  const double j = kCellBounds.max_joint_deg;
  c.Six(doc, "home_deg", "", -j, j, " degrees", kDeg, &cell.home, true);
  ReadErrorModel(c, doc, &cell.error_model);
  if (!r.failed()) CheckConsistency(r, cell);
  r.Finish();
  if (r.failed()) return std::nullopt;
  return cell;
}

std::optional<exec::Cell> ParseCell(std::string_view json_text, ValidationErrors* errors) {
  if (json_text.size() > kCellBounds.max_document_bytes) {
    *errors = {};
    errors->errors.push_back({"", "a cell document is at most " +
                                      std::to_string(kCellBounds.max_document_bytes) + " bytes"});
    return std::nullopt;
  }
  std::optional<json> doc = ParseJsonText(json_text, 8, errors);
  if (!doc) return std::nullopt;
  return ParseCell(*doc, errors);
}

namespace {

// Angles written to 1e-9 degree, lengths to 1e-9 m: enough for a round trip well inside the
// executor's tolerances, short enough to read.
ordered_json Deg(double radians) {
  return ordered_json(JsonNumber(std::round(radians / kDeg * 1e9) / 1e9));
}
ordered_json Metres(double m) { return ordered_json(JsonNumber(std::round(m * 1e9) / 1e9)); }

ordered_json SixDeg(const exec::Joints& q) {
  ordered_json out = ordered_json::array();
  for (double v : q) out.push_back(Deg(v));
  return out;
}

}  // namespace

ordered_json PoseToJson(const Eigen::Isometry3d& pose) {
  const Eigen::Vector3d t = pose.translation();
  const Eigen::Vector3d rpy = CellReader::RpyOf(pose.linear());
  return {{"position", {Metres(t.x()), Metres(t.y()), Metres(t.z())}},
          {"rpy_deg", {Deg(rpy[0]), Deg(rpy[1]), Deg(rpy[2])}}};
}

ordered_json CellToJson(const exec::Cell& cell) {
  const exec::OpwParams& k = cell.kinematics;
  ordered_json signs = ordered_json::array();
  for (int s : k.signs) signs.push_back(s);
  ordered_json bin = PoseToJson(cell.bin);
  bin["walls"] = cell.bin_walls;
  bin["wall_height"] = Metres(cell.wall_height);
  const exec::ErrorModel& e = cell.error_model;
  return {{"version", cell.version},
          {"name", cell.name},
          {"base", PoseToJson(cell.base)},
          {"kinematics",
           {{"a1", Metres(k.a1)},
            {"a2", Metres(k.a2)},
            {"b", Metres(k.b)},
            {"c1", Metres(k.c1)},
            {"c2", Metres(k.c2)},
            {"c3", Metres(k.c3)},
            {"c4", Metres(k.c4)},
            {"offsets_deg", SixDeg(k.offsets)},
            {"signs", signs}}},
          {"limits",
           {{"lower_deg", SixDeg(cell.limits.lower)},
            {"upper_deg", SixDeg(cell.limits.upper)},
            {"max_speed_deg_s", SixDeg(cell.limits.max_speed)},
            {"max_accel_deg_s2", SixDeg(cell.limits.max_accel)}}},
          {"tool", PoseToJson(cell.tool)},
          {"pick", PoseToJson(cell.pick)},
          {"bin", bin},
          {"approach_height", Metres(cell.approach_height)},
          {"safe_height", Metres(cell.safe_height)},
          {"rate_hz", ordered_json(JsonNumber(cell.rate_hz))},
          {"pick_seconds", ordered_json(JsonNumber(cell.pick_seconds))},
          {"release_seconds", ordered_json(JsonNumber(cell.release_seconds))},
          {"home_deg", SixDeg(cell.home)},
          {"error_model",
           {{"sigma_x", Metres(e.sigma_x)},
            {"sigma_y", Metres(e.sigma_y)},
            {"sigma_yaw_deg", Deg(e.sigma_yaw)},
            {"bias_x", Metres(e.bias_x)},
            {"bias_y", Metres(e.bias_y)},
            {"bias_yaw_deg", Deg(e.bias_yaw)},
            {"drift_x", Metres(e.drift_x)}}}};
}

}  // namespace jp::api
