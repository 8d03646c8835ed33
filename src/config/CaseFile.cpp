// Case-file reading and validation with toml++. Host-only: this file includes no Kokkos header
// (nvcc's front end rejects toml++), and in a CUDA build it is compiled by the host compiler.
#include "CaseConfig.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <sstream>

namespace icedem {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// Allowed interval of a number.
struct Range {
  double lo = -kInf, hi = kInf;
  bool loInclusive = true, hiInclusive = true;
  bool contains(double v) const {
    return std::isfinite(v) && (loInclusive ? v >= lo : v > lo) && (hiInclusive ? v <= hi : v < hi);
  }
  std::string text() const {
    std::ostringstream s;
    s.precision(10);
    if (lo == -kInf && hi == kInf)
      return "any finite number";
    if (hi == kInf) {
      s << (loInclusive ? ">= " : "> ") << lo;
    } else if (lo == -kInf) {
      s << (hiInclusive ? "<= " : "< ") << hi;
    } else {
      s << (loInclusive ? "[" : "(") << lo << ", " << hi << (hiInclusive ? "]" : ")");
    }
    return s.str();
  }
};

Range atLeast(double v) { return {v, kInf, true, true}; }
Range above(double v) { return {v, kInf, false, true}; }
Range between(double a, double b) { return {a, b, true, true}; }

enum class Kind { Double, Int, String, Vec3, StringList, Bool, NumList };

/// One key of a table: its type, where its value goes and what it may be.
struct Entry {
  std::string key;
  Kind kind;
  void *target;
  Range range;
  std::vector<std::string> choices; // for strings and string lists
  std::string help;
  bool hasUnset = false; // a number whose default means "not given"
  double unset = 0.0;
};

struct Table {
  std::string name;
  std::vector<Entry> entries;
  void num(const std::string &k, double &v, Range r, const std::string &help) {
    entries.push_back({k, Kind::Double, &v, r, {}, help});
  }
  /// A number that may be left out: `unset` (its default) means "not given".
  void optionalNum(const std::string &k, double &v, double unset, Range r, const std::string &help) {
    entries.push_back({k, Kind::Double, &v, r, {}, help, true, unset});
  }
  void integer(const std::string &k, int &v, Range r, const std::string &help) {
    entries.push_back({k, Kind::Int, &v, r, {}, help});
  }
  void str(const std::string &k, std::string &v, std::vector<std::string> choices, const std::string &help) {
    entries.push_back({k, Kind::String, &v, {}, std::move(choices), help});
  }
  void vec3(const std::string &k, Array3 &v, const std::string &help) {
    entries.push_back({k, Kind::Vec3, &v, {}, {}, help});
  }
  void strList(const std::string &k, std::vector<std::string> &v, std::vector<std::string> choices,
               const std::string &help) {
    entries.push_back({k, Kind::StringList, &v, {}, std::move(choices), help});
  }
  void boolean(const std::string &k, bool &v, const std::string &help) {
    entries.push_back({k, Kind::Bool, &v, {}, {}, help});
  }
  void numList(const std::string &k, std::vector<double> &v, Range r, const std::string &help) {
    entries.push_back({k, Kind::NumList, &v, r, {}, help});
  }
};

void describeRun(RunConfig &r, Table &t) {
  t.name = "run";
  t.num("end_time", r.endTime, above(0), "simulated time [s]");
  t.num("dt", r.dt, atLeast(0), "time step [s]; 0 = dt_safety x the stable bound");
  t.num("dt_safety", r.dtSafety, {0, 1, false, true}, "fraction of the stable time-step bound used when dt = 0");
  t.integer("sort_interval", r.sortInterval, atLeast(0), "steps between sort-by-cell; 0 = never");
  t.num("skin_ratio", r.skinRatio, {0, 2, false, true}, "Verlet skin / largest particle diameter");
  t.num("record_interval", r.recordInterval, above(0), "simulated time between load records [s]");
  t.num("progress_interval", r.progressInterval, above(0), "wall time between progress lines [s]");
  t.num("snapshot_interval", r.snapshotInterval, atLeast(0),
        "simulated time between snapshots (snapshots.h5 + snapshots.xdmf) [s]; 0 = none");
  t.num("max_speed", r.maxSpeed, above(0), "a particle faster than this stops the run [m/s]");
  t.boolean("kernel_timers", r.kernelTimers,
            "time every labelled kernel (a device fence after each; off: faster small runs on a GPU)");
  t.str("kernel_items", r.kernelItems, {"auto", "particle", "slot", "fused"},
        "work items of the bond and contact kernels: the engine's choice by backend (fused on a GPU, particle on a "
        "CPU), one per particle, one per bond slot, or one fused kernel of bonds and contacts (every choice gives "
        "the same result bit for bit)");
  t.str("closing_kernel", r.closingKernel, {"auto", "reduce", "reduce_teams", "wall_list"},
        "passes of the closing kernel (walls, water, second half kick): the engine's choice (the wall list), one "
        "reduction, the one reduction over teams with its sums a value of fixed size for 1 or 4 walls, or the wall "
        "forces on the particles within reach of a wall alone, then water and kick (every choice gives the same "
        "result bit for bit)");
  t.str("drift_kernel", r.driftKernel, {"fused", "separate"},
        "where the first half kick and the drift of a step are done: in the previous step's closing kernel, "
        "whenever nothing reads the state between the two steps, or in a kernel of their own every step (either "
        "gives the same result bit for bit)");
  t.str("forces_ahead", r.forcesAhead, {"auto", "on", "off"},
        "whether a step after which nothing reads the state launches the next step's bond and contact kernel "
        "before the host has read the step's loads, so that the device works while the host moves the structure: "
        "the engine's choice (on with a GPU, off on a host backend), on or off (every choice gives the same result bit "
        "for bit)");
  t.str("folded_close", r.foldedClose, {"auto", "on", "off"},
        "whether the bond and contact kernel launched ahead (run.forces_ahead) also does the water, kick and drift "
        "of the particles away from the walls, leaving the next closing kernel the particles within reach of a "
        "wall: the engine's choice (from 25 000 owned particles on a GPU, every size on a host backend), on at "
        "every size, or off (every choice gives the same result bit for bit)");
  t.vec3("gravity", r.gravity, "gravitational acceleration [m/s^2]");
  t.num("checkpoint_interval", r.checkpointInterval, atLeast(0),
        "wall time between checkpoints (checkpoint.h5; also at the end and on SIGINT/SIGTERM) [s]; 0 = only on a "
        "signal");
}

void describeIce(IceConfig &c, Table &t) {
  t.name = "ice";
  t.num("density", c.density, above(0), "ice density [kg/m^3]");
  t.num("diameter", c.diameter, above(0), "particle diameter [m]");
  t.num("youngs_modulus", c.youngsModulus, atLeast(0), "Young's modulus [Pa] (give this or kn)");
  t.num("kn", c.kn, atLeast(0), "particle normal stiffness K_n [N/m] (give this or youngs_modulus)");
  t.num("ks_ratio", c.ksRatio, {0, 1, false, true}, "K_s / K_n");
}

void describeContact(ContactConfig &c, Table &t) {
  t.name = "contact";
  t.num("mu_pp", c.muPP, atLeast(0), "particle-particle friction");
  t.num("e_pp", c.ePP, {0, 1, false, true}, "particle-particle restitution");
  t.num("mu_wp", c.muWP, atLeast(0), "wall-particle friction");
  t.num("e_wp", c.eWP, {0, 1, false, true}, "wall-particle restitution");
  t.str("model", c.model, {"linear", "hertz"},
        "contact law of unbonded pairs: linear spring-dashpot with K_n, or Hertz-Mindlin with the bonds' Young's "
        "modulus (the wall rigid)");
  t.num("poisson_ratio", c.poissonRatio, {0, 0.5, true, false}, "Hertz: Poisson's ratio of the ice");
}

void describeBond(BondConfig &c, Table &t) {
  t.name = "bond";
  t.num("radius_ratio", c.radiusRatio, {0, 1, false, true}, "bond radius / smaller particle radius");
  t.num("sigma_b_max", c.sigmaBMax, above(0), "maximum bond strength [Pa]");
  t.num("tau_ratio", c.tauRatio, above(0), "shear strength / normal strength");
  t.optionalNum("salinity", c.salinity, -1.0, {0, 100, true, true},
                "ice salinity [ppt]; with temperature: sigma_b = exp(-4.29 sqrt(v_b)) sigma_b_max");
  t.optionalNum("temperature", c.temperature, -1e9, {-273.15, 0, false, false}, "ice temperature [deg C], below 0");
  t.num("damping_ratio", c.dampingRatio, {-1, 1, true, true}, "bond damping ratio; -1 = that of e_pp");
  t.str("failure_force", c.failureForce, {"transmitted", "elastic"},
        "break test on the transmitted (elastic + viscous) or the elastic bond force and moments");
  t.str("normal_stress", c.normalStress, {"signed", "absolute"},
        "normal stress of the break test: signed F_n/A (tension positive) or |F_n|/A (Eq. 3 as printed)");
}

void describePlate(PlateConfig &c, Table &t) {
  t.name = "plate";
  t.num("length", c.length, above(0), "extent along x [m]");
  t.num("width", c.width, above(0), "extent along y [m]");
  t.integer("layers", c.layers, between(1, 1000), "particle layers through the thickness");
  t.str("packing", c.packing, {"cubic", "hex", "random"}, "in-plane packing (cubic: square, the model rule)");
  t.integer("seed", c.seed, between(0, 2147483647), "random packing seed");
  t.num("polydispersity", c.polydispersity, {0, 0.5, true, false}, "random packing: radius spread (1 +- p) D/2");
  t.num("bond_gap_ratio", c.bondGapRatio, between(0, 1), "random packing: bond surface gaps up to this x D");
  t.vec3("origin", c.origin, "lower corner of the particle centres [m]");
  t.strList("fixed_edges", c.fixedEdges, {"x-", "x+", "y-", "y+"}, "edges whose particles are fixed");
  t.strList("driven_edges", c.drivenEdges, {"x-", "x+", "y-", "y+"}, "edges whose particles move at drive_velocity");
  t.vec3("drive_velocity", c.driveVelocity, "velocity of the driven edges [m/s]");
  t.boolean("floating", c.floating, "start at the floating equilibrium draft (needs [water])");
}

void describeWater(WaterConfig &c, Table &t) {
  t.name = "water";
  t.num("density", c.density, above(0), "water density [kg/m^3]");
  t.num("level", c.level, {}, "sea level z [m]");
  t.num("drag_coefficient", c.drag, atLeast(0), "quadratic drag coefficient on the submerged projected area");
  t.vec3("current", c.current, "water velocity [m/s]");
}

void describeStructure(StructureConfig &c, Table &t) {
  t.name = "structure";
  t.str("shape", c.shape, {"cylinder", "upward_cone", "downward_cone", "combined_cone", "profile"},
        "surface of revolution");
  t.num("waterline_diameter", c.waterlineDiameter, above(0), "diameter at the waterline [m]");
  t.num("upward_angle", c.upwardAngle, {0, 90, false, false}, "upward cone angle from the horizontal [deg]");
  t.num("downward_angle", c.downwardAngle, {0, 90, false, false}, "downward cone angle from the horizontal [deg]");
  t.num("column_diameter", c.columnDiameter, above(0), "diameter of the pile the cones meet (necks) [m]");
  t.num("junction", c.junction, {}, "combined cone: height of its widest section [m]");
  t.num("top", c.top, {}, "top of the structure [m]");
  t.num("bottom", c.bottom, {}, "bottom of the structure [m]");
  t.numList("profile_r", c.profileR, atLeast(0), "shape = profile: meridian radii [m]");
  t.numList("profile_z", c.profileZ, {}, "shape = profile: meridian heights, ascending [m]");
  t.vec3("position", c.position, "axis point at the waterline [m]");
  t.vec3("velocity", c.velocity, "towing velocity [m/s] (motion = towed)");
  t.str("motion", c.motion, {"towed", "fixed"}, "towed by a carriage through the spring, or on fixed ground");
  t.num("mass", c.mass, above(0), "structure mass M [kg] (of each leg)");
  t.num("damping_ratio", c.dampingRatio, between(0, 1), "structure damping ratio xi");
  t.num("stiffness", c.stiffness, above(0), "structure stiffness K [N/m] (of each leg)");
  t.numList("leg_x", c.legX, {}, "a jacket: each leg's axis offset from position along x [m]");
  t.numList("leg_y", c.legY, {}, "a jacket: each leg's axis offset from position along y [m]");
  t.str("coupling", c.coupling, {"separate", "deck"},
        "a jacket's legs: each on its own spring (separate) or one rigid deck that translates and turns");
}

void describeBeam(BeamConfig &c, Table &t) {
  t.name = "beam";
  t.num("length", c.length, above(0), "sample length along x [m]");
  t.num("width", c.width, above(0), "sample width b along y [m]");
  t.num("height", c.height, above(0), "sample height h along z [m]");
  t.str("packing", c.packing, {"cubic", "random"}, "particle packing");
  t.integer("seed", c.seed, between(0, 2147483647), "random packing seed");
  t.num("bond_gap_ratio", c.bondGapRatio, between(0, 1), "random packing: bond surface gaps up to this x D");
  t.num("polydispersity", c.polydispersity, {0, 0.5, true, false}, "random packing: radius spread (1 +- p) D/2");
}

void describeBending(BendingConfig &c, Table &t) {
  t.name = "bending";
  t.num("span", c.span, above(0), "support distance L0 [m]");
  t.num("roller_radius", c.rollerRadius, above(0), "roller radius [m]");
  t.num("speed", c.speed, above(0), "loading-roller speed [m/s]");
  t.num("stop_drop", c.stopDrop, {0, 1, false, false}, "stop once the load falls below this fraction of its peak");
}

void describeSphere(SphereConfig &c, Table &t) {
  t.name = "sphere";
  t.num("radius", c.radius, above(0), "radius [m]");
  t.num("density", c.density, above(0), "density [kg/m^3]");
  t.vec3("position", c.position, "centre [m]");
  t.vec3("velocity", c.velocity, "initial velocity [m/s]");
}

void describeWall(WallConfig &c, Table &t) {
  t.name = "wall";
  t.str("name", c.name, {}, "name used in the load output");
  t.str("type", c.type, {"plane", "cylinder"}, "wall shape");
  t.vec3("point", c.point, "plane: a point on it; cylinder: a point on its axis [m]");
  t.vec3("axis", c.axis, "plane: outward normal; cylinder: axis direction");
  t.vec3("velocity", c.velocity, "constant velocity [m/s]");
  t.num("radius", c.radius, atLeast(0), "cylinder radius [m]");
  t.num("half_length", c.halfLength, atLeast(0), "cylinder half length [m]; 0 = unbounded");
}

std::string where(const toml::node &node, const std::string &fallback) {
  const auto &src = node.source();
  std::ostringstream s;
  if ((src.path && *src.path == "--set") || src.begin.line == 0)
    return "--set";
  s << (src.path ? *src.path : fallback) << ":" << src.begin.line << ":" << src.begin.column;
  return s.str();
}

std::string show(const toml::node &node) {
  std::ostringstream s;
  node.visit([&](auto &&v) {
    if constexpr (toml::is_string<decltype(v)>)
      s << '"' << v.get() << '"';
    else
      s << v;
  });
  return s.str();
}

[[noreturn]] void fail(const toml::node &node, const std::string &file, const std::string &key,
                       const std::string &what) {
  throw ConfigError(where(node, file) + ": " + key + " = " + show(node) + ": " + what);
}

double asNumber(const toml::node &node, const std::string &file, const std::string &key) {
  if (auto v = node.as_floating_point())
    return v->get();
  if (auto v = node.as_integer())
    return double(v->get());
  fail(node, file, key, "expected a number");
}

void assign(const Entry &e, const toml::node &node, const std::string &file, const std::string &key) {
  switch (e.kind) {
  case Kind::Double: {
    const double v = asNumber(node, file, key);
    if (!e.range.contains(v))
      fail(node, file, key, "out of range; allowed: " + e.range.text() + " (" + e.help + ")");
    *static_cast<double *>(e.target) = v;
    break;
  }
  case Kind::Int: {
    auto iv = node.as_integer();
    if (!iv)
      fail(node, file, key, "expected an integer");
    const double v = double(iv->get());
    if (!e.range.contains(v))
      fail(node, file, key, "out of range; allowed: " + e.range.text() + " (" + e.help + ")");
    *static_cast<int *>(e.target) = int(iv->get());
    break;
  }
  case Kind::String: {
    auto sv = node.as_string();
    if (!sv)
      fail(node, file, key, "expected a string");
    const std::string v = sv->get();
    if (!e.choices.empty()) {
      bool ok = false;
      std::string list;
      for (const auto &c : e.choices) {
        ok = ok || c == v;
        list += (list.empty() ? "\"" : ", \"") + c + "\"";
      }
      if (!ok)
        fail(node, file, key, "not allowed; allowed: " + list);
    }
    *static_cast<std::string *>(e.target) = v;
    break;
  }
  case Kind::Vec3: {
    auto arr = node.as_array();
    if (!arr || arr->size() != 3)
      fail(node, file, key, "expected an array of 3 numbers");
    Array3 v;
    for (int k = 0; k < 3; ++k) {
      v[k] = asNumber(*arr->get(k), file, key);
      if (!std::isfinite(v[k]))
        fail(node, file, key, "expected finite numbers");
    }
    *static_cast<Array3 *>(e.target) = v;
    break;
  }
  case Kind::Bool: {
    auto bv = node.as_boolean();
    if (!bv)
      fail(node, file, key, "expected true or false");
    *static_cast<bool *>(e.target) = bv->get();
    break;
  }
  case Kind::NumList: {
    auto arr = node.as_array();
    if (!arr)
      fail(node, file, key, "expected an array of numbers");
    std::vector<double> out;
    for (const auto &item : *arr) {
      const double v = asNumber(item, file, key);
      if (!e.range.contains(v))
        fail(item, file, key, "element out of range; allowed: " + e.range.text());
      out.push_back(v);
    }
    *static_cast<std::vector<double> *>(e.target) = out;
    break;
  }
  case Kind::StringList: {
    auto arr = node.as_array();
    if (!arr)
      fail(node, file, key, "expected an array of strings");
    std::vector<std::string> out;
    for (const auto &item : *arr) {
      auto sv = item.as_string();
      if (!sv)
        fail(node, file, key, "expected an array of strings");
      bool ok = e.choices.empty();
      std::string list;
      for (const auto &c : e.choices) {
        ok = ok || c == sv->get();
        list += (list.empty() ? "\"" : ", \"") + c + "\"";
      }
      if (!ok)
        fail(item, file, key, "element \"" + sv->get() + "\" not allowed; allowed: " + list);
      out.push_back(sv->get());
    }
    *static_cast<std::vector<std::string> *>(e.target) = out;
    break;
  }
  }
}

void parseTable(const Table &schema, const toml::table &tbl, const std::string &file, const std::string &prefix) {
  for (const auto &[k, node] : tbl) {
    const std::string key = prefix + std::string(k.str());
    const Entry *found = nullptr;
    for (const auto &e : schema.entries)
      if (e.key == k.str())
        found = &e;
    if (!found) {
      std::string list;
      for (const auto &e : schema.entries)
        list += (list.empty() ? "" : ", ") + e.key;
      fail(node, file, key, "unknown key; allowed in [" + schema.name + "]: " + list);
    }
    assign(*found, node, file, key);
  }
}

/// Runs `fn(table-name, describe)` for every single table of a case.
using Describer = std::function<void(Table &)>;

std::vector<std::pair<std::string, Describer>> singleTables(CaseConfig &c) {
  return {{"run", [&](Table &t) { describeRun(c.run, t); }},
          {"ice", [&](Table &t) { describeIce(c.ice, t); }},
          {"contact", [&](Table &t) { describeContact(c.contact, t); }},
          {"bond", [&](Table &t) { describeBond(c.bond, t); }},
          {"plate", [&](Table &t) { describePlate(c.plate, t); }},
          {"water", [&](Table &t) { describeWater(c.water, t); }},
          {"structure", [&](Table &t) { describeStructure(c.structure, t); }},
          {"beam", [&](Table &t) { describeBeam(c.beam, t); }},
          {"bending", [&](Table &t) { describeBending(c.bending, t); }}};
}

/// Sets `key=value` (dotted key, numeric parts index arrays) in the document.
void applyOverride(toml::table &doc, const std::string &text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0)
    throw ConfigError("--set " + text + ": expected key=value (for example --set run.end_time=0.5)");
  std::string key = text.substr(0, eq), value = text.substr(eq + 1);
  while (!key.empty() && key.back() == ' ')
    key.pop_back();
  toml::table parsed;
  try {
    parsed = toml::parse("v = " + value, std::string_view("--set"));
  } catch (const toml::parse_error &) {
    try { // a bare word is taken as a string
      parsed = toml::parse("v = \"" + value + "\"", std::string_view("--set"));
    } catch (const toml::parse_error &err) {
      throw ConfigError("--set " + text + ": value is not valid TOML: " + std::string(err.description()));
    }
  }
  std::vector<std::string> parts;
  std::stringstream ss(key);
  for (std::string p; std::getline(ss, p, '.');)
    parts.push_back(p);
  toml::node *cur = &doc;
  for (size_t k = 0; k + 1 < parts.size(); ++k) {
    if (auto t = cur->as_table()) {
      if (!t->contains(parts[k]))
        t->insert(parts[k], toml::table{});
      cur = t->get(parts[k]);
    } else if (auto a = cur->as_array()) {
      char *end = nullptr;
      const long idx = std::strtol(parts[k].c_str(), &end, 10);
      if (*end || idx < 0 || size_t(idx) >= a->size())
        throw ConfigError("--set " + text + ": '" + parts[k] + "' is not an index of " + key);
      cur = a->get(size_t(idx));
    } else {
      throw ConfigError("--set " + text + ": '" + parts[k] + "' is not a table in " + key);
    }
  }
  auto t = cur->as_table();
  if (!t)
    throw ConfigError("--set " + text + ": cannot set " + key);
  t->insert_or_assign(parts.back(), *parsed.get("v"));
}

void checkCrossFields(const CaseConfig &c) {
  const std::string f = c.path;
  if ((c.ice.youngsModulus > 0) == (c.ice.kn > 0))
    throw ConfigError(f + ": [ice] needs exactly one of youngs_modulus (> 0) and kn (> 0); given youngs_modulus = " +
                      std::to_string(c.ice.youngsModulus) + ", kn = " + std::to_string(c.ice.kn));
  const bool hasS = c.bond.salinity >= 0, hasT = c.bond.temperature > -1e8;
  if (hasS != hasT)
    throw ConfigError(f + ": [bond] salinity and temperature go together; give both or neither");
  if (!c.plate.present && !c.beam.present && c.spheres.empty())
    throw ConfigError(f + ": the case has no particles: give a [plate], a [beam] or at least one [[sphere]]");
  if (c.plate.present && c.plate.packing == "random" && c.plate.layers != 1)
    throw ConfigError(f + ": plate.packing = \"random\" builds one layer of particles; plate.layers = " +
                      std::to_string(c.plate.layers) + " (allowed: 1)");
  // Every position within 1e9 m of the origin: beyond it no cell grid holds the scene (and
  // round-off eats the particle sizes).
  auto num = [](double v) {
    std::ostringstream s;
    s << v;
    return s.str();
  };
  // Positions within 1e9 m of the origin (beyond, no cell grid holds the scene and round-off
  // eats the particle sizes); nothing may start faster than run.max_speed (the run would stop
  // at its first record).
  struct Vector {
    std::string key;
    const Array3 *v;
    bool position;
  };
  std::vector<Vector> vectors;
  if (c.plate.present)
    vectors.insert(vectors.end(),
                   {{"plate.origin", &c.plate.origin, true}, {"plate.drive_velocity", &c.plate.driveVelocity, false}});
  if (c.structure.present)
    vectors.insert(vectors.end(), {{"structure.position", &c.structure.position, true},
                                   {"structure.velocity", &c.structure.velocity, false}});
  if (c.water.present)
    vectors.push_back({"water.current", &c.water.current, false});
  for (size_t k = 0; k < c.spheres.size(); ++k) {
    const std::string key = "sphere[" + std::to_string(k) + "].";
    vectors.insert(vectors.end(), {{key + "position", &c.spheres[k].position, true},
                                   {key + "velocity", &c.spheres[k].velocity, false}});
  }
  for (const auto &w : c.walls)
    vectors.insert(vectors.end(), {{"wall '" + w.name + "' point", &w.point, true},
                                   {"wall '" + w.name + "' velocity", &w.velocity, false}});
  for (const auto &[key, v, position] : vectors) {
    const Array3 &x = *v;
    const double speed = std::sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]);
    const std::string text = key + " = [" + num(x[0]) + ", " + num(x[1]) + ", " + num(x[2]) + "]";
    if (position && !(std::fabs(x[0]) < 1e9 && std::fabs(x[1]) < 1e9 && std::fabs(x[2]) < 1e9))
      throw ConfigError(f + ": " + text + "; allowed: coordinates within 1e9 m of the origin");
    if (!position && !(speed < c.run.maxSpeed))
      throw ConfigError(f + ": " + text + ", a speed of " + num(speed) +
                        " m/s; allowed: below run.max_speed = " + num(c.run.maxSpeed) + " m/s");
  }
  if (c.plate.floating && !c.water.present)
    throw ConfigError(f + ": plate.floating = true needs a [water] table");
  if (c.structure.present && c.structure.shape == "profile") {
    if (c.structure.profileR.size() != c.structure.profileZ.size() || c.structure.profileR.size() < 2 ||
        c.structure.profileR.size() > 12)
      throw ConfigError(f + ": structure.profile_r and profile_z need the same number of points, 2 to 12");
    for (size_t k = 1; k < c.structure.profileZ.size(); ++k)
      if (c.structure.profileZ[k] < c.structure.profileZ[k - 1])
        throw ConfigError(f + ": structure.profile_z must ascend");
  }
  if (c.structure.present && std::fabs(c.run.recordInterval - kStructureLoadRecord) > 1e-12)
    throw ConfigError(f + ": run.record_interval = " + std::to_string(c.run.recordInterval) +
                      " s with a [structure]; allowed: 0.001 (the ice load on a structure is recorded and analysed "
                      "as means over 1 ms in every case, so that F0, Fb and Fc mean the same everywhere)");
  if (c.structure.present && !(c.structure.bottom < c.structure.top))
    throw ConfigError(f + ": structure.bottom must be below structure.top");
  const size_t legs = c.structure.present ? std::max<size_t>(1, c.structure.legX.size()) : 0;
  if (c.structure.present) {
    const StructureConfig &s = c.structure;
    if (s.legX.size() != s.legY.size())
      throw ConfigError(f + ": structure.leg_x has " + std::to_string(s.legX.size()) + " values and leg_y " +
                        std::to_string(s.legY.size()) + "; one (leg_x, leg_y) per leg");
    if (s.legX.size() == 1)
      throw ConfigError(f + ": structure.leg_x and leg_y give one leg; a jacket has two or more (one leg: leave "
                            "them out and place it by structure.position)");
  }
  if (c.walls.size() + legs + (c.bending.present ? 3 : 0) > 8)
    throw ConfigError(f + ": at most 8 walls (each leg of the structure and the rollers included)");
  if (c.bending.present) {
    if (!c.beam.present)
      throw ConfigError(f + ": [bending] needs a [beam] to bend");
    if (!(c.bending.span < c.beam.length))
      throw ConfigError(f + ": bending.span = " + std::to_string(c.bending.span) +
                        " must be shorter than beam.length = " + std::to_string(c.beam.length));
  }
  for (const auto &w : c.walls) {
    const double a2 = w.axis[0] * w.axis[0] + w.axis[1] * w.axis[1] + w.axis[2] * w.axis[2];
    if (!(a2 > 0))
      throw ConfigError(f + ": wall '" + w.name + "': axis must be a non-zero vector");
    if (w.type == "cylinder" && !(w.radius > 0))
      throw ConfigError(f + ": wall '" + w.name + "': a cylinder needs radius > 0");
  }
  // Every wall names its own columns of the records: no two alike, none the structure's or a
  // bending roller's.
  std::vector<std::string> names;
  if (c.structure.present)
    for (const auto &n : structureLegNames(c.structure))
      names.push_back(n);
  if (c.structure.present && legs > 1)
    names.push_back("structure"); // the whole jacket's columns
  if (c.bending.present)
    names.insert(names.end(), {"support_left", "support_right", "loader"});
  for (const auto &w : c.walls) {
    if (w.name.empty())
      throw ConfigError(f + ": a [[wall]] needs a name (its columns in the load records)");
    if (std::find(names.begin(), names.end(), w.name) != names.end())
      throw ConfigError(f + ": wall name '" + w.name +
                        "' is taken (by another wall, the structure or a bending roller)");
    names.push_back(w.name);
  }
}

} // namespace

CaseConfig loadCase(const std::string &path, const std::vector<std::string> &overrides) {
  toml::table doc;
  try {
    doc = toml::parse_file(path);
  } catch (const toml::parse_error &err) {
    const auto &src = err.source();
    std::ostringstream s;
    s << path << ":" << src.begin.line << ":" << src.begin.column << ": TOML syntax error: " << err.description();
    throw ConfigError(s.str());
  } catch (const std::exception &err) {
    throw ConfigError(path + ": cannot read the case file (" + err.what() + ")");
  }
  for (const auto &o : overrides)
    applyOverride(doc, o);

  CaseConfig c;
  c.path = path;
  auto singles = singleTables(c);
  for (const auto &[k, node] : doc) {
    const std::string name(k.str());
    if (name == "derived")
      continue; // written by icedem into case.resolved.toml; ignored on input
    if (name == "title") {
      auto sv = node.as_string();
      if (!sv)
        fail(node, path, name, "expected a string");
      c.title = sv->get();
      continue;
    }
    bool done = false;
    for (auto &[tname, describe] : singles) {
      if (tname != name)
        continue;
      auto tbl = node.as_table();
      if (!tbl)
        fail(node, path, name, "expected a table [" + name + "]");
      Table schema;
      describe(schema);
      parseTable(schema, *tbl, path, name + ".");
      if (name == "plate")
        c.plate.present = true;
      if (name == "beam")
        c.beam.present = true;
      if (name == "water")
        c.water.present = true;
      if (name == "structure")
        c.structure.present = true;
      if (name == "bending")
        c.bending.present = true;
      done = true;
    }
    if (done)
      continue;
    if (name == "sphere" || name == "wall") {
      auto arr = node.as_array();
      if (!arr || !arr->is_array_of_tables())
        fail(node, path, name, "expected [[" + name + "]] tables");
      for (size_t idx = 0; idx < arr->size(); ++idx) {
        Table schema;
        const std::string prefix = name + "." + std::to_string(idx) + ".";
        if (name == "sphere") {
          c.spheres.emplace_back();
          describeSphere(c.spheres.back(), schema);
        } else {
          c.walls.emplace_back();
          c.walls.back().name = "wall" + std::to_string(idx);
          describeWall(c.walls.back(), schema);
        }
        parseTable(schema, *arr->get(idx)->as_table(), path, prefix);
      }
      continue;
    }
    fail(node, path, name,
         "unknown key; allowed at the top level: title, run, ice, contact, bond, plate, water, structure, beam, "
         "bending, "
         "[[sphere]], "
         "[[wall]]");
  }
  checkCrossFields(c);
  return c;
}

namespace {

/// Shortest decimal that reads back as the same double, always with a '.' or exponent (TOML float).
std::string formatDouble(double v) {
  char buf[40];
  for (int precision = 6; precision <= 17; ++precision) {
    std::snprintf(buf, sizeof buf, "%.*g", precision, v);
    if (std::strtod(buf, nullptr) == v)
      break;
  }
  std::string out = buf;
  if (out.find_first_of(".eEn") == std::string::npos)
    out += ".0";
  return out;
}

std::string quoted(const std::string &v) {
  std::string o = "\"";
  for (char ch : v) {
    if (ch == '"' || ch == '\\')
      o += '\\';
    o += ch;
  }
  return o + "\"";
}

std::string valueText(const Entry &e) {
  switch (e.kind) {
  case Kind::Double:
    return formatDouble(*static_cast<const double *>(e.target));
  case Kind::Int:
    return std::to_string(*static_cast<const int *>(e.target));
  case Kind::String:
    return quoted(*static_cast<const std::string *>(e.target));
  case Kind::Vec3: {
    const auto &v = *static_cast<const Array3 *>(e.target);
    return "[" + formatDouble(v[0]) + ", " + formatDouble(v[1]) + ", " + formatDouble(v[2]) + "]";
  }
  case Kind::Bool:
    return *static_cast<const bool *>(e.target) ? "true" : "false";
  case Kind::NumList: {
    std::string out = "[";
    for (double v : *static_cast<const std::vector<double> *>(e.target))
      out += (out.size() > 1 ? ", " : "") + formatDouble(v);
    return out + "]";
  }
  case Kind::StringList: {
    std::string out = "[";
    for (const auto &item : *static_cast<const std::vector<std::string> *>(e.target))
      out += (out.size() > 1 ? ", " : "") + quoted(item);
    return out + "]";
  }
  }
  return "";
}

void writeTable(std::ostringstream &s, const std::string &header, const Table &schema) {
  s << header << "\n";
  for (const auto &e : schema.entries) {
    if (e.hasUnset && *static_cast<const double *>(e.target) == e.unset) {
      s << "# " << e.key << " not given: " << e.help << "\n";
      continue;
    }
    std::string line = e.key + " = " + valueText(e);
    if (line.size() < 40)
      line.resize(40, ' ');
    s << line << " # " << e.help << "\n";
  }
  s << "\n";
}

} // namespace

std::string caseFileReference() {
  CaseConfig c;
  SphereConfig sphere;
  WallConfig wall;
  auto kindText = [](const Entry &e) {
    switch (e.kind) {
    case Kind::Double:
      return std::string("number");
    case Kind::Int:
      return std::string("integer");
    case Kind::String:
      return std::string("string");
    case Kind::Vec3:
      return std::string("[x, y, z]");
    case Kind::StringList:
      return std::string("list of strings");
    case Kind::Bool:
      return std::string("true / false");
    case Kind::NumList:
      return std::string("list of numbers");
    }
    return std::string();
  };
  auto allowed = [](const Entry &e) {
    if (!e.choices.empty()) {
      std::string t;
      for (size_t k = 0; k < e.choices.size(); ++k)
        t += (k ? ", " : "") + std::string("`") + e.choices[k] + "`";
      return t;
    }
    if (e.kind == Kind::Double || e.kind == Kind::Int || e.kind == Kind::NumList)
      return e.range.text();
    return std::string();
  };
  auto escape = [](std::string t) {
    std::string out;
    for (char ch : t)
      out += ch == '|' ? std::string("\\|") : std::string(1, ch);
    return out;
  };
  std::ostringstream s;
  s << "# Case-file reference\n\n"
    << "Every key of a case file (TOML), with its type, default, allowed values and meaning, as\n"
    << "`icedem reference` prints it from the schema the reader checks against. A case gives `title`\n"
    << "and the tables it needs; `[plate]`, `[beam]`, `[water]`, `[structure]` and `[bending]` are\n"
    << "present only when given; `[[sphere]]` and `[[wall]]` may repeat. Any key may be set from the\n"
    << "command line: `icedem run CASE --set table.key=value`.\n";
  auto table = [&](const std::string &header, const Table &schema) {
    s << "\n## `" << header << "`\n\n| key | type | default | allowed | meaning |\n| --- | --- | --- | --- | --- |\n";
    for (const auto &e : schema.entries) {
      const bool unset = e.hasUnset && *static_cast<const double *>(e.target) == e.unset;
      s << "| `" << e.key << "` | " << kindText(e) << " | "
        << (unset ? std::string("not given") : "`" + escape(valueText(e)) + "`") << " | " << escape(allowed(e)) << " | "
        << escape(e.help) << " |\n";
    }
  };
  for (auto &[name, describe] : singleTables(c)) {
    Table schema;
    describe(schema);
    table("[" + name + "]", schema);
  }
  {
    Table schema;
    describeSphere(sphere, schema);
    table("[[sphere]]", schema);
  }
  {
    Table schema;
    describeWall(wall, schema);
    table("[[wall]]", schema);
  }
  return s.str();
}

std::string resolvedCaseToml(const CaseConfig &config, const std::vector<std::pair<std::string, double>> &derived) {
  CaseConfig c = config;
  std::ostringstream s;
  s << "# icedem: fully resolved case (every parameter, defaults included, and derived values)\n"
    << "# source: " << config.path << "\n\n"
    << "title = " << quoted(c.title) << "\n\n";
  for (auto &[name, describe] : singleTables(c)) {
    if ((name == "plate" && !c.plate.present) || (name == "beam" && !c.beam.present) ||
        (name == "water" && !c.water.present) || (name == "structure" && !c.structure.present) ||
        (name == "bending" && !c.bending.present))
      continue;
    Table schema;
    describe(schema);
    writeTable(s, "[" + name + "]", schema);
  }
  for (auto &sphere : c.spheres) {
    Table schema;
    describeSphere(sphere, schema);
    writeTable(s, "[[sphere]]", schema);
  }
  for (auto &wall : c.walls) {
    Table schema;
    describeWall(wall, schema);
    writeTable(s, "[[wall]]", schema);
  }
  s << "[derived] # computed by icedem from the values above\n";
  for (const auto &[k, v] : derived)
    s << k << " = " << formatDouble(v) << "\n";
  return s.str();
}

} // namespace icedem
