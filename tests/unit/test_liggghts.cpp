// LIGGGHTS interop without LIGGGHTS: what the exported deck says, what it refuses, and that
// importing dumps recovers bodies exactly (poses, velocities, spins) from synthetic dumps
// written the way LIGGGHTS writes them. The run itself is tests/pipeline/cli_liggghts.sh.
#include <algorithm>
#include <Eigen/Geometry>
#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <random>
#include <regex>

#include "core/error.hpp"
#include "snapshot/liggghts_export.hpp"
#include "snapshot/liggghts_import.hpp"
#include "snapshot/liggghts_map.hpp"
#include "support/dem_cases.hpp"
#include "support/paths.hpp"

using namespace dem_cases;

namespace {

const std::string kClump3 =
    "[[shape]]\nname = \"tri\"\nmaterial = \"A\"\nspheres = [[0.0, 0.0, 0.0, 4e-4], [5e-4, 0.0, 0.0, 3e-4], [0.0, 4e-4, 1e-4, 2e-4]]\n";
const std::string kClump2 = "[[shape]]\nname = \"duo\"\nmaterial = \"B\"\nspheres = [[0.0, 0.0, 0.0, 3e-4], [4e-4, 0.0, 0.0, 3e-4]]\n";

std::string two_materials() {
  return material("A", 1000, 25e6, 0.25) + material("B", 1500, 50e6, 0.3) + material("W", 1190, 2.5e8, 0.25) +
         interaction("A", "A", 0.3, 0.5, 0.05, "cdt") + interaction("A", "B", 0.35, 0.6, 0.04, "cdt") +
         interaction("B", "B", 0.4, 0.7, 0.03, "cdt") + interaction("A", "W", 0.3, 0.3, 0.02, "cdt") +
         interaction("B", "W", 0.3, 0.3, 0.0, "none") + interaction("W", "W", 0.3, 0.3);
}
std::string box() {
  return "[[wall]]\ntype = \"box\"\nmin = [0.0, 0.0, 0.0]\nmax = [0.02, 0.01, 0.03]\nopen = [\"z+\"]\nmaterial = \"W\"\n";
}
std::string factory(const std::string& mix, const std::string& rate) {
  return "[[factory]]\nregion = { type = \"cylinder\", base = [0.01, 0.005, 0.01], axis = [0.0, 0.0, 1.0], radius = 0.004, height = 0.01 }\n"
         "mix = " + mix + "\nrate = " + rate + "\nvelocity = [0.0, 0.0, -0.5]\n";
}
std::string clump_scenario() {
  return simulation(2e-6, 0, 0, -9.81, 0.05) + two_materials() + kClump3 + kClump2 + box() +
         factory("[{ shape = \"tri\", count = 30 }, { shape = \"duo\", count = 10 }]", "400.0");
}

const std::string& deck_text(const snapshot::ExportedDeck& d, const std::string& name) {
  for (const auto& [n, content] : d.files)
    if (n == name) return content;
  throw std::runtime_error("no file " + name);
}

std::string refusal(const std::string& toml) {
  try {
    snapshot::export_liggghts(compile(toml), "case.toml");
  } catch (const core::InputError& e) {
    return e.what();
  }
  return "(accepted)";
}

// The numbers after `key` on its line.
std::vector<double> numbers_after(const std::string& text, const std::string& key) {
  const auto p = text.find(key);
  if (p == std::string::npos) return {};
  std::istringstream line(text.substr(p + key.size(), text.find('\n', p) - p - key.size()));
  std::vector<double> v;
  for (double x; line >> x;) v.push_back(x);
  return v;
}

int count(const std::string& text, const std::string& what) {
  int n = 0;
  for (std::size_t p = text.find(what); p != std::string::npos; p = text.find(what, p + 1)) ++n;
  return n;
}

}  // namespace

TEST(LiggghtsExport, DeckCarriesTheScenario) {
  const auto m = compile(clump_scenario());
  const auto deck = snapshot::export_liggghts(m, "case.toml");
  const std::string& d = deck_text(deck, snapshot::kDeckFile);
  EXPECT_NE(d.find("exported by segheap " SEGHEAP_VERSION " from case.toml"), std::string::npos);
  EXPECT_NE(d.find("create_box 3 domain"), std::string::npos);
  // Young's moduli E = 2G(1+nu) back from the shear moduli, in type order
  EXPECT_EQ(numbers_after(d, "youngsModulus peratomtype "),
            (std::vector<double>{m.materials[0].youngs_modulus(), m.materials[1].youngs_modulus(), m.materials[2].youngs_modulus()}));
  EXPECT_NEAR(m.materials[1].youngs_modulus(), 50e6, 1e-6);
  // per-pair matrices, symmetric, row by row; the "none" pair gets rolling coefficient 0
  EXPECT_NE(d.find("coefficientRestitution peratomtypepair 3 0.3 0.35 0.3 0.35 0.4 0.3 0.3 0.3 0.3"), std::string::npos);
  EXPECT_NE(d.find("coefficientRollingFriction peratomtypepair 3 0.05 0.04 0.02 0.04 0.03 0 0.02 0 0"), std::string::npos);
  EXPECT_NE(d.find("pair_style gran model hertz tangential history rolling_friction cdt"), std::string::npos);
  // union mass properties, not LIGGGHTS's Monte Carlo estimate
  EXPECT_EQ(count(d, "particletemplate/multisphere"), 2);
  // bodies' kinetic energy from the multisphere computes: ke/atom reads 0 for their atoms
  // (measured: 0 against 1.1e-5 J for 240 falling clumps), so a settled stop never waited
  EXPECT_NE(d.find("compute ke_t all ke/multisphere\ncompute ke_r all erotate/multisphere"), std::string::npos);
  EXPECT_EQ(d.find("ke/atom"), std::string::npos);
  std::smatch mass;
  ASSERT_TRUE(std::regex_search(d, mass, std::regex("type 1 mass ([0-9.e+-]+) inertia_tensor ([0-9.e+-]+) 0 0")));
  EXPECT_EQ(std::stod(mass[1]), m.shapes[0].mass);  // exactly: shortest round-trip text
  EXPECT_EQ(std::stod(mass[2]), m.shapes[0].inertia.x());
  EXPECT_EQ(count(d, "use_density"), 2);
  // segheap's counts, the factory rate shared 3:1 by count
  EXPECT_NE(d.find("nparticles 30 particlerate 300 "), std::string::npos);
  EXPECT_NE(d.find("nparticles 10 particlerate 100 "), std::string::npos);
  EXPECT_NE(d.find("region factory1 cylinder z 0.01 0.005 0.004 0.01 0.02 units box"), std::string::npos);
  EXPECT_NE(d.find("orientation random"), std::string::npos);
  EXPECT_NE(d.find("fix integrate all multisphere"), std::string::npos);
  EXPECT_NE(d.find("post/final.liggghts id type mol x y z vx vy vz radius"), std::string::npos);
  EXPECT_NE(d.find("run 500000"), std::string::npos);  // 1 s at 2 µs
  // the open-topped box: 5 faces, two triangles each
  EXPECT_EQ(count(deck_text(deck, "wall1-box_faces.stl"), "facet normal"), 10);
  // the map lists atom types by material and templates by shape
  const auto map = snapshot::decode_map(deck_text(deck, snapshot::kMapFile), "map");
  EXPECT_TRUE(map.multisphere);
  EXPECT_DOUBLE_EQ(map.time_step, 2e-6);
  ASSERT_EQ(map.skeleton.materials.size(), 3u);
  ASSERT_EQ(map.skeleton.shapes.size(), 2u);
  EXPECT_EQ(map.skeleton.shapes[1].name, "duo");
  EXPECT_EQ(map.skeleton.shapes[1].material, 1u);
  EXPECT_DOUBLE_EQ(map.skeleton.shapes[0].mass, m.shapes[0].mass);
  EXPECT_TRUE(map.skeleton.has_container);
}

namespace {

// 50 balls poured at once, with the given settled stop
snapshot::ExportedDeck ball_pour_deck(const std::string& settled) {
  return snapshot::export_liggghts(compile(simulation(2e-6, 0, 0, -9.81, 0.05) + two_materials() + sphere_shape("ball", "A", 5e-4) +
                                           box() + factory("[{ shape = \"ball\", count = 50 }]", "\"once\"") +
                                           "[stop]\nsettled = " + settled + "\n"),
                                   "s.toml");
}

}  // namespace

TEST(LiggghtsExport, SpheresUseSphereTemplatesAndSettledLoop) {
  const auto deck = ball_pour_deck("{ kinetic_energy_per_body = 1e-9, after_insertion = true }");
  const std::string& d = deck_text(deck, snapshot::kDeckFile);
  EXPECT_NE(d.find("particletemplate/sphere"), std::string::npos);
  EXPECT_EQ(numbers_after(d, "radius constant "), std::vector<double>{5e-4});
  EXPECT_NE(d.find("fix integrate all nve/sphere"), std::string::npos);
  EXPECT_NE(d.find("omegax omegay omegaz radius"), std::string::npos);
  // "once": the whole count at the first insertion step
  EXPECT_EQ(numbers_after(d, "nparticles 50 particlerate ").at(0), 50 / 2e-6);
  EXPECT_NE(d.find(" insert_every 1 overlapcheck"), std::string::npos);
  EXPECT_NE(d.find("variable ke_per_body equal (c_ke_t+c_ke_r)/50"), std::string::npos);
  EXPECT_NE(d.find("compute ke_t all reduce sum c_ke_atom\ncompute ke_r all erotate/sphere"), std::string::npos);
  EXPECT_NE(d.find("if \"${ke_per_body} < 1e-09\" then \"jump SELF settled\""), std::string::npos);
  EXPECT_NE(d.find("if \"${now} >= 500000\" then \"jump SELF settled\""), std::string::npos);
  EXPECT_FALSE(snapshot::decode_map(deck_text(deck, snapshot::kMapFile), "map").multisphere);
  EXPECT_EQ(d.find("c_fastest"), std::string::npos);  // no max_speed, no speed test
}

TEST(LiggghtsExport, SettledMaxSpeedIsTestedOnTheFastestSphere) {
  const auto deck = ball_pour_deck("{ kinetic_energy_per_body = 1e-9, max_speed = 0.02 }");
  const std::string& d = deck_text(deck, snapshot::kDeckFile);
  EXPECT_NE(d.find("variable speed atom sqrt(vx*vx+vy*vy+vz*vz)\ncompute fastest all reduce max v_speed\n"
                   "thermo_style custom step atoms c_ke_t c_ke_r c_fastest cpu"), std::string::npos) << d;
  EXPECT_NE(d.find("variable fastest equal c_fastest\n"), std::string::npos);
  EXPECT_NE(d.find("if \"${ke_per_body} < 1e-09 && ${fastest} < 0.02\" then \"jump SELF settled\""), std::string::npos) << d;
}

TEST(LiggghtsExport, EpsdCarriesItsRollingDamping) {
  std::string text = clump_scenario();
  for (auto p = text.find("\"cdt\""); p != std::string::npos; p = text.find("\"cdt\"")) text.replace(p, 5, "\"epsd\"");
  const std::string d = deck_text(snapshot::export_liggghts(compile(text), "e.toml"), snapshot::kDeckFile);  // (a copy: the deck is a temporary)
  EXPECT_NE(d.find("rolling_friction epsd"), std::string::npos);
  // the default damping ratio 0.3 for every pair (LIGGGHTS 3.8 runs this deck: checked by hand)
  EXPECT_NE(d.find("coefficientRollingViscousDamping peratomtypepair 3 0.3 0.3 0.3 0.3 0.3 0.3 0.3 0.3 0.3"), std::string::npos);
}

TEST(LiggghtsExport, RefusesWhatLiggghtsCannotReproduce) {
  const std::string base = simulation(2e-6, 0, 0, -9.81, 0.05) + two_materials() + kClump3 + sphere_shape("ball", "A", 5e-4);
  EXPECT_NE(refusal(base + box() + factory("[{ shape = \"tri\", count = 3 }, { shape = \"ball\", count = 3 }]", "\"once\""))
                .find("mixes one-sphere shapes with clumps"),
            std::string::npos);
  EXPECT_NE(refusal(base + box() + particle("ball", 0.01, 0.005, 0.01)).find("[[particle]]"), std::string::npos);
  EXPECT_NE(refusal(base + box()).find("no [[factory]]"), std::string::npos);
  EXPECT_NE(refusal(base + plane(0, 0.6, 0.8, "W") + factory("[{ shape = \"ball\", count = 3 }]", "\"once\"")).find("plane wall whose normal"),
            std::string::npos);
  // a deck of mixed rolling models or restitution LIGGGHTS rejects
  std::string mixed = clump_scenario();
  mixed.replace(mixed.find("\"cdt\""), 5, "\"epsd\"");
  EXPECT_NE(refusal(mixed).find("both \"cdt\" and \"epsd\""), std::string::npos);
  std::string low_e = clump_scenario();
  low_e.replace(low_e.find("restitution = 0.3"), 17, "restitution = 0.02");
  EXPECT_NE(refusal(low_e).find("below 0.05"), std::string::npos);
  EXPECT_NE(refusal(mixed).find("case.toml"), std::string::npos);  // the error names the scenario
}

TEST(LiggghtsMap, RoundTripsAndRefusesForeignFiles) {
  const auto deck = snapshot::export_liggghts(compile(clump_scenario()), "case.toml");
  const auto map = snapshot::decode_map(deck_text(deck, snapshot::kMapFile), "map");
  const auto again = snapshot::decode_map(snapshot::encode_map(map), "map2");
  EXPECT_EQ(snapshot::encode_map(again), snapshot::encode_map(map));
  EXPECT_EQ(again.skeleton.shapes[0].spheres, map.skeleton.shapes[0].spheres);
  auto why = [](const std::string& text) {
    try {
      snapshot::decode_map(text, "m.json");
    } catch (const core::InputError& e) {
      return std::string(e.what());
    }
    return std::string("(accepted)");
  };
  EXPECT_NE(why("{ not json").find("not JSON"), std::string::npos);
  EXPECT_NE(why("{\"format\": \"other\"}").find("not a segheap type map"), std::string::npos);
  EXPECT_NE(why("{\"format\": \"segheap-liggghts-map\", \"version\": 1}").find("malformed"), std::string::npos);
}

// --- import: synthetic dumps of known bodies

namespace {

struct TrueBody {
  int shape;
  Eigen::Vector3d x, v, w;
  Eigen::Quaterniond q;
};

// Writes the bodies' spheres as LIGGGHTS would: ids consecutive within a body in template order.
std::string text_dump(const snapshot::LiggghtsMap& map, const std::vector<TrueBody>& bodies, long step, bool vtk = false) {
  std::ostringstream rows, pts, ids, types, mols, vels, rads;
  rows.precision(12), pts.precision(12), vels.precision(12), rads.precision(12);
  long id = 1, n = 0;
  for (std::size_t b = 0; b < bodies.size(); ++b) {
    const auto& tb = bodies[b];
    const auto& sh = map.skeleton.shapes[tb.shape];
    for (const auto& sp : sh.spheres) {
      const Eigen::Vector3d r = tb.q * Eigen::Vector3d(sp[0], sp[1], sp[2]);
      const Eigen::Vector3d x = tb.x + r, v = tb.v + tb.w.cross(r);
      rows << id << " " << sh.material + 1 << " " << b + 1 << " " << x.x() << " " << x.y() << " " << x.z() << " " << v.x() << " "
           << v.y() << " " << v.z() << " " << sp[3] << "\n";
      pts << x.x() << " " << x.y() << " " << x.z() << "\n";
      ids << id << " ";
      types << sh.material + 1 << " ";
      mols << b + 1 << " ";
      vels << v.x() << " " << v.y() << " " << v.z() << " ";
      rads << sp[3] << " ";
      ++id, ++n;
    }
  }
  std::ostringstream o;
  if (!vtk) {
    o << "ITEM: TIMESTEP\n" << step << "\nITEM: NUMBER OF ATOMS\n" << n << "\nITEM: BOX BOUNDS ff ff ff\n0 1\n0 1\n0 1\n"
      << "ITEM: ATOMS id type mol x y z vx vy vz radius \n" << rows.str();
  } else {
    o << "# vtk DataFile Version 5.1\nGenerated by LIGGGHTS\nASCII\nDATASET POLYDATA\nPOINTS " << n << " float\n" << pts.str()
      << "VERTICES " << n + 1 << " " << n << "\nOFFSETS vtktypeint64\n";
    for (long k = 0; k <= n; ++k) o << k << " ";
    o << "\nCONNECTIVITY vtktypeint64\n";
    for (long k = 0; k < n; ++k) o << k << " ";
    o << "\nPOINT_DATA " << n << "\nFIELD FieldData 5\nid 1 " << n << " int\n" << ids.str() << "\nmol 1 " << n << " int\n"
      << mols.str() << "\ntype 1 " << n << " int\n" << types.str() << "\nv 3 " << n << " double\n" << vels.str() << "\nradius 1 " << n
      << " double\n" << rads.str() << "\n";
  }
  return o.str();
}

std::vector<TrueBody> random_bodies(int n) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<TrueBody> out;
  for (int k = 0; k < n; ++k) {
    TrueBody b;
    b.shape = k % 2;
    b.x = Eigen::Vector3d(0.01 + 0.005 * u(rng), 0.005 + 0.004 * u(rng), 0.01 + 0.008 * u(rng));
    b.v = Eigen::Vector3d(u(rng), u(rng), u(rng)) * 0.3;
    b.w = Eigen::Vector3d(u(rng), u(rng), u(rng)) * 50;
    b.q = Eigen::Quaterniond(Eigen::Vector4d(u(rng), u(rng), u(rng), u(rng)).normalized());
    out.push_back(b);
  }
  return out;
}

std::filesystem::path write_temp(const std::string& name, const std::string& text) {
  static const auto dir = testing_support::scratch("liggghts-import");
  const auto p = dir / name;
  std::ofstream(p) << text;
  return p;
}

// Positions, velocities and sphere placement exact; spin and turn about the axis of a
// two-sphere body (shape 1, "duo") cannot be seen in its spheres, so only the rest is compared.
void expect_recovered(const snapshot::ImportResult& r, const snapshot::LiggghtsMap& map, const std::vector<TrueBody>& bodies,
                      double tol_x, double tol_v) {
  ASSERT_EQ(r.snapshot.bodies.size(), bodies.size());
  for (std::size_t b = 0; b < bodies.size(); ++b) {
    const auto& got = r.snapshot.bodies[b];
    const auto& want = bodies[b];
    EXPECT_EQ(got.id, std::int64_t(b + 1));
    ASSERT_EQ(got.shape, std::uint32_t(want.shape));
    const Eigen::Vector3d x(got.position[0], got.position[1], got.position[2]);
    const Eigen::Vector3d v(got.velocity[0], got.velocity[1], got.velocity[2]);
    Eigen::Vector3d w(got.angular_velocity[0], got.angular_velocity[1], got.angular_velocity[2]);
    const Eigen::Quaterniond q(got.orientation[0], got.orientation[1], got.orientation[2], got.orientation[3]);
    EXPECT_LT((x - want.x).norm(), tol_x) << "body " << b;
    EXPECT_LT((v - want.v).norm(), tol_v) << "body " << b;
    for (const auto& sp : map.skeleton.shapes[want.shape].spheres) {
      const Eigen::Vector3d p(sp[0], sp[1], sp[2]);
      EXPECT_LT((q * p + x - (want.q * p + want.x)).norm(), tol_x) << "body " << b;
    }
    Eigen::Vector3d w_want = want.w;
    if (want.shape == 1) {  // the duo's axis is x in its principal frame
      const Eigen::Vector3d axis = want.q * Eigen::Vector3d::UnitX();
      w -= axis * axis.dot(w), w_want -= axis * axis.dot(w_want);
    }
    EXPECT_LT((w - w_want).norm(), tol_v * 1e4) << "body " << b;
  }
}

}  // namespace

TEST(LiggghtsImport, RecoversBodiesFromTextAndVtkDumps) {
  const auto map = snapshot::decode_map(deck_text(snapshot::export_liggghts(compile(clump_scenario()), "case.toml"), snapshot::kMapFile), "map");
  const auto bodies = random_bodies(20);
  // one file with two frames: the last is imported unless --step picks one
  const auto text = write_temp("two.liggghts", text_dump(map, {bodies[0]}, 100) + text_dump(map, bodies, 2500));
  const auto r = snapshot::import_liggghts({text}, map);
  EXPECT_EQ(r.step, 2500);
  EXPECT_DOUBLE_EQ(r.snapshot.time, 2500 * 2e-6);
  EXPECT_EQ(r.steps_available, (std::vector<std::int64_t>{100, 2500}));
  EXPECT_EQ(r.atoms, 50u);  // 10 three-sphere + 10 two-sphere bodies
  expect_recovered(r, map, bodies, 1e-11, 1e-9);
  EXPECT_EQ(snapshot::import_liggghts({text}, map, 100).snapshot.bodies.size(), 1u);
  EXPECT_EQ(r.snapshot.materials[1].name, "B");

  const auto vtk = write_temp("frame_2500.vtk", text_dump(map, bodies, 0, true));
  const auto rv = snapshot::import_liggghts({vtk}, map);
  EXPECT_EQ(rv.step, 2500);  // from the file name
  expect_recovered(rv, map, bodies, 1e-9, 1e-7);
  std::filesystem::remove(text);
  std::filesystem::remove(vtk);
}

TEST(LiggghtsImport, RefusesDumpsThatDoNotFit) {
  const auto map = snapshot::decode_map(deck_text(snapshot::export_liggghts(compile(clump_scenario()), "case.toml"), snapshot::kMapFile), "map");
  const auto bodies = random_bodies(4);
  auto why = [&](const std::vector<std::filesystem::path>& files, std::optional<std::int64_t> step = std::nullopt) {
    try {
      snapshot::import_liggghts(files, map, step);
    } catch (const core::InputError& e) {
      return std::string(e.what());
    }
    return std::string("(accepted)");
  };
  const auto good = write_temp("good.liggghts", text_dump(map, bodies, 10));
  EXPECT_NE(why({good, good}).find("appears twice"), std::string::npos);
  EXPECT_NE(why({good}, 11).find("step 11 is not in the dumps (they hold 10)"), std::string::npos);
  // a clump whose spheres moved apart is not rigid: not this deck's clump
  std::string text = text_dump(map, bodies, 10);
  const auto row = text.find("\n2 1 1 ") + 1;
  const auto x_at = text.find(' ', text.find(' ', text.find(' ', row) + 1) + 1) + 1;
  text.insert(x_at, "9");
  const auto bent = write_temp("bent.liggghts", text);
  EXPECT_NE(why({bent}).find("does not keep its template's shape"), std::string::npos);
  // radii no template has
  std::string r = text_dump(map, bodies, 10);
  r = std::regex_replace(r, std::regex(" 0\\.0004\n"), " 0.00041\n");
  const auto radii = write_temp("radii.liggghts", r);
  EXPECT_NE(why({radii}).find("matches no template"), std::string::npos);
  // text that is no dump; a dump without mol for a multisphere deck
  const auto junk = write_temp("junk.liggghts", "hello\n");
  EXPECT_NE(why({junk}).find("junk.liggghts:1"), std::string::npos);
  std::string no_mol = text_dump(map, bodies, 10);
  no_mol.replace(no_mol.find("id type mol"), 11, "id type nix");
  const auto nm = write_temp("nomol.liggghts", no_mol);
  EXPECT_NE(why({nm}).find("no mol column"), std::string::npos);
  // ids, types, steps and counts that are no whole number in range (casting them was undefined)
  std::string huge_id = text_dump(map, bodies, 10);
  huge_id.replace(huge_id.find("\n1 1 1 ") + 1, 1, "1e300");
  const auto hi = write_temp("hugeid.liggghts", huge_id);
  EXPECT_NE(why({hi}).find("id must be a whole number from 0 to"), std::string::npos) << why({hi});
  std::string neg_type = text_dump(map, bodies, 10);
  neg_type.replace(neg_type.find("\n1 1 1 ") + 3, 1, "-2");
  const auto nt = write_temp("negtype.liggghts", neg_type);
  EXPECT_NE(why({nt}).find("type must be a whole number"), std::string::npos) << why({nt});
  const auto vtk = write_temp("fields_1.vtk", "# vtk DataFile Version 2.0\nx\nASCII\nDATASET POLYDATA\nPOINTS 1 float\n0 0 0\n"
                                              "POINT_DATA 1\nFIELD FieldData 1\nid 4e110 1 int\n1\n");
  EXPECT_NE(why({vtk}).find("field id's components must be a whole number from 1 to 9"), std::string::npos) << why({vtk});
  const auto points = write_temp("points_1.vtk", "# vtk DataFile Version 2.0\nx\nASCII\nDATASET POLYDATA\nPOINTS 1e19 float\n0 0 0\n");
  EXPECT_NE(why({points}).find("the POINTS count must be a whole number"), std::string::npos) << why({points});
  for (const auto& p : {good, bent, radii, junk, nm, hi, nt, vtk, points}) std::filesystem::remove(p);
}

TEST(LiggghtsImport, ReadsDenormalsAsLiggghtsWritesThem) {
  const auto map = snapshot::decode_map(deck_text(snapshot::export_liggghts(compile(clump_scenario()), "case.toml"), snapshot::kMapFile), "map");
  auto bodies = random_bodies(2);
  bodies[0].v = bodies[0].w = Eigen::Vector3d::Zero();
  std::string text = text_dump(map, bodies, 5);
  // LIGGGHTS prints velocities that decayed to nothing as denormals
  text = std::regex_replace(text, std::regex("(\n1 1 1 [^ ]+ [^ ]+ [^ ]+ )0 "), "$016.465392448e-319 ");
  ASSERT_NE(text.find("6.465392448e-319"), std::string::npos);
  const auto file = write_temp("denormal.liggghts", text);
  const auto r = snapshot::import_liggghts({file}, map);
  EXPECT_EQ(r.snapshot.bodies.size(), 2u);
  EXPECT_LT(std::abs(r.snapshot.bodies[0].velocity[0]), 1e-300);
  std::filesystem::remove(file);
}

// LIGGGHTS has one skin: a deck of a scenario with per-sphere skins takes the widest and
// says so among its notes.
TEST(LiggghtsExport, PerSphereSkinsExportTheWidestAndSaySo) {
  std::string t = clump_scenario();
  t.insert(t.find("duration"), "skin = 4e-4\nskin_min = 1e-4\n");
  const auto deck = snapshot::export_liggghts(compile(t), "case.toml");
  EXPECT_EQ(numbers_after(deck_text(deck, snapshot::kDeckFile), "neighbor "), std::vector<double>{4e-4});
  EXPECT_EQ(std::count_if(deck.notes.begin(), deck.notes.end(), [](const std::string& n) { return n.rfind("skin_min: ", 0) == 0; }), 1);
  const auto one = snapshot::export_liggghts(compile(clump_scenario()), "case.toml");
  EXPECT_EQ(std::count_if(one.notes.begin(), one.notes.end(), [](const std::string& n) { return n.rfind("skin_min", 0) == 0; }), 0);
}
