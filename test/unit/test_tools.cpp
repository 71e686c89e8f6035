// The command-line tools, run as a user would: output format, reference values, and
// usage errors that name the flag with exit status 2.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

namespace {

constexpr double kPi = 3.14159265358979323846;

struct Result {
  int status = -1;
  std::string out;
  std::string err;
};

Result run(const std::string& command, const std::string& input = "") {
  const std::string dir = ::testing::TempDir();
  const std::string in = dir + "/tool_in.txt", err = dir + "/tool_err.txt";
  {
    std::FILE* f = std::fopen(in.c_str(), "w");
    std::fputs(input.c_str(), f);
    std::fclose(f);
  }
  const std::string full = std::string(ADCS_TOOLS_DIR) + "/" + command + " < " + in + " 2> " + err;
  Result r;
  std::FILE* p = popen(full.c_str(), "r");
  std::array<char, 4096> buf{};
  while (std::fgets(buf.data(), buf.size(), p) != nullptr) r.out += buf.data();
  const int raw = pclose(p);
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  std::FILE* e = std::fopen(err.c_str(), "r");
  while (e != nullptr && std::fgets(buf.data(), buf.size(), e) != nullptr) r.err += buf.data();
  if (e != nullptr) std::fclose(e);
  return r;
}

std::vector<double> numbers(const std::string& line) {
  std::istringstream is(line);
  std::vector<double> v;
  double x;
  while (is >> x) v.push_back(x);
  return v;
}

}  // namespace

TEST(AdcsEnv, FieldMatchesOfficialIgrf14AndReportsBadLines) {
  // Official IGRF-14 code, geocentric N/E/D in nT (issue's reference values), 0.5 nT.
  const Result r = run("adcs_env field",
                       "12.5 -40 6800 2024-09-22T12:44:00\n"
                       "not a line\n"
                       "-33 150 7100 2026-03-01T00:00:00\n");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("line 2"), std::string::npos) << r.err;
  std::istringstream lines(r.out);
  std::string l1, l2, l3;
  std::getline(lines, l1);
  std::getline(lines, l2);
  std::getline(lines, l3);
  const auto a = numbers(l1), b = numbers(l3);
  ASSERT_EQ(a.size(), 3u) << r.out;
  ASSERT_EQ(b.size(), 3u) << r.out;
  EXPECT_NEAR(a[0], 23458.4595, 0.5);
  EXPECT_NEAR(a[1], -6228.2707, 0.5);
  EXPECT_NEAR(a[2], 6606.5036, 0.5);
  EXPECT_NEAR(b[0], 17330.1573, 0.5);
  EXPECT_NEAR(b[1], 3529.0010, 0.5);
  EXPECT_NEAR(b[2], -35991.1465, 0.5);
  // Degree 1 differs from degree 13 by hundreds of nT.
  const Result d1 = run("adcs_env field --degree 1", "12.5 -40 6800 2024-09-22T12:44:00\n");
  EXPECT_EQ(d1.status, 0);
  EXPECT_GT(std::abs(numbers(d1.out)[0] - a[0]), 100.0);
}

TEST(AdcsEnv, SunGmstDensity) {
  const Result sun = run("adcs_env sun 2024-09-22T12:44:00");
  ASSERT_EQ(sun.status, 0) << sun.err;
  const auto s = numbers(sun.out);
  ASSERT_EQ(s.size(), 4u);
  EXPECT_NEAR(s[0], -1.0, 1e-6);                  // the September equinox: RA 180 deg
  EXPECT_NEAR(s[3], 1.00346 * 149597870.7, 5e4);  // km
  const Result g = run("adcs_env gmst 2000-01-01T12:00:00");
  ASSERT_EQ(g.status, 0);
  // GMST at J2000.0 is 280.46062 deg (IAU 1982, Meeus eq. 12.4; UT1 = UTC here).
  EXPECT_NEAR(numbers(g.out)[0], 280.46062 * kPi / 180.0, 2e-5);
  const Result rho = run("adcs_env density 400");
  EXPECT_NEAR(numbers(rho.out)[0], 3.725e-12, 1e-16);  // table 9
}

TEST(AdcsEnv, UsageErrorsExitTwo) {
  EXPECT_EQ(run("adcs_env field --degree 14", "").status, 2);
  EXPECT_EQ(run("adcs_env field --degree x1", "").status, 2);
  EXPECT_NE(run("adcs_env field --degree x1", "").err.find("--degree"), std::string::npos);
  EXPECT_EQ(run("adcs_env field --bogus 1", "").status, 2);
  EXPECT_NE(run("adcs_env field --bogus 1", "").err.find("--bogus"), std::string::npos);
  EXPECT_EQ(run("adcs_env moon 2024-09-22T12:44:00").status, 2);
  EXPECT_EQ(run("adcs_env sun").status, 2);
  EXPECT_EQ(run("adcs_env sun 2024-99-01T00:00:00").status, 2);
  EXPECT_EQ(run("adcs_env density abc").status, 2);
  EXPECT_EQ(run("adcs_env --help").status, 0);
  EXPECT_NE(run("adcs_env --help").out.find("field"), std::string::npos);
}

TEST(AdcsPropagate, CsvFormatAndTorqueFreeConservation) {
  const Result r =
      run("adcs_propagate --torques none --duration 20 --dt 0.1 --out-every 5 --out -");
  ASSERT_EQ(r.status, 0) << r.err;
  std::istringstream lines(r.out);
  std::string header;
  std::getline(lines, header);
  EXPECT_EQ(header, "t,wx,wy,wz,a11,a12,a13,a21,a22,a23,a31,a32,a33,Hx,Hy,Hz");
  std::vector<std::vector<double>> rows;
  std::string line;
  while (std::getline(lines, line)) {
    for (char& c : line) c = (c == ',') ? ' ' : c;
    rows.push_back(numbers(line));
  }
  ASSERT_EQ(rows.size(), 5u);  // t = 0, 5, 10, 15, 20
  EXPECT_EQ(rows[0][0], 0.0);
  EXPECT_EQ(rows[4][0], 20.0);
  for (const auto& row : rows) ASSERT_EQ(row.size(), 16u);
  // Defaults: the report's w0 = [12, -9, -11] deg/s and A0 = identity.
  EXPECT_NEAR(rows[0][1], 12 * kPi / 180, 1e-11);
  EXPECT_NEAR(rows[0][3], -11 * kPi / 180, 1e-11);
  EXPECT_EQ(rows[0][4], 1.0);
  // Torque-free: H in ECI is constant.
  for (int i = 13; i < 16; ++i) EXPECT_NEAR(rows[4][i], rows[0][i], 1e-12);
}

TEST(AdcsPropagate, OverridesAndUsageErrors) {
  const Result r =
      run("adcs_propagate --torques gg,mf --inertia 1,2,3 --w0 0,0,1 --duration 1 --dt 0.5");
  ASSERT_EQ(r.status, 0) << r.err;
  std::istringstream lines(r.out);
  std::string header, first;
  std::getline(lines, header);
  std::getline(lines, first);
  for (char& c : first) c = (c == ',') ? ' ' : c;
  const auto v = numbers(first);
  EXPECT_NEAR(v[15], 3.0 * kPi / 180.0, 1e-12);  // H_z = I_z w_z with I_z = 3
  for (const char* bad :
       {"--w0 1,2", "--w0 1,2,x", "--dt -1", "--duration abc", "--torques gg,foo", "--frobnicate",
        "--A0 1,0,0,0,1,0,0,0,2", "--inertia 1,2,-3", "--out-every 0"}) {
    const std::string word = bad;
    const std::string tail = word.rfind("--duration", 0) == 0 ? "" : " --duration 1";
    const Result b = run("adcs_propagate " + word + tail);
    EXPECT_EQ(b.status, 2) << bad;
    const std::string flag = word.substr(0, word.find(' '));
    EXPECT_NE(b.err.find(flag), std::string::npos) << bad << ": " << b.err;
  }
  EXPECT_EQ(run("adcs_propagate --help").status, 0);
}

TEST(AdcsSim, CsvHeaderIsTheColumnTable) {
  // --csv-columns lists the table the header and every row are written from: the same names
  // in the same order, each with its unit, and every row has one value per column.
  const Result columns = run("adcs_sim --csv-columns");
  ASSERT_EQ(columns.status, 0) << columns.err;
  std::vector<std::string> names;
  std::istringstream lines(columns.out);
  for (std::string line; std::getline(lines, line);) {
    const std::size_t space = line.find(' ');
    ASSERT_NE(space, std::string::npos) << line;  // "name unit"
    names.push_back(line.substr(0, space));
  }
  const std::string csv = ::testing::TempDir() + "/sim_columns.csv";
  const Result sim = run("adcs_sim --quiet --duration 1 --out " + csv);
  ASSERT_EQ(sim.status, 0) << sim.err;
  std::FILE* f = std::fopen(csv.c_str(), "r");
  ASSERT_NE(f, nullptr);
  std::array<char, 8192> buf{};
  std::vector<std::string> rows;
  while (std::fgets(buf.data(), buf.size(), f) != nullptr) rows.emplace_back(buf.data());
  std::fclose(f);
  ASSERT_EQ(rows.size(), 11u);  // the header, ticks 0..9 of 0.1 s (config/mission.yaml)
  std::string header;
  for (std::size_t i = 0; i < names.size(); ++i) header += (i ? "," : "") + names[i];
  EXPECT_EQ(rows[0], header + "\n");
  EXPECT_EQ(names.front(), "t");
  EXPECT_EQ(names.back(), "res_bound");
  for (const std::string& row : rows) {
    EXPECT_EQ(static_cast<std::size_t>(std::count(row.begin(), row.end(), ',')), names.size() - 1);
  }
  EXPECT_EQ(rows[1].rfind("0.000,DETUMBLE_COARSE,", 0), 0u) << rows[1];
}

TEST(AdcsSim, SummaryJsonLayout) {
  // 20 s of coarse detumbling: the summary's first keys in order, ", " and ": " separators,
  // 9 significant digits (orbit period 5676.97803 s from config/orbit.yaml, docs/model.md),
  // null where a metric does not apply yet (no detumble time, no pointing, no fault).
  const std::string json = ::testing::TempDir() + "/sim_summary.json";
  const Result sim = run("adcs_sim --quiet --duration 20 --summary-json " + json);
  ASSERT_EQ(sim.status, 0) << sim.err;
  std::FILE* f = std::fopen(json.c_str(), "r");
  ASSERT_NE(f, nullptr);
  std::array<char, 16384> buf{};
  const std::string text = std::fgets(buf.data(), buf.size(), f) ? buf.data() : "";
  std::fclose(f);
  EXPECT_EQ(text.rfind("{\"duration_s\": 20, \"orbit_period_s\": 5676.97803, \"detumble_time_s\": "
                       "-1, \"rate_after_fine_deg_s\": -1, \"DETUMBLE_COARSE_time_s\": 20, ",
                       0),
            0u)
      << text;
  EXPECT_NE(text.find("\"propellant_per_orbit_g\": null, "), std::string::npos) << text;
  EXPECT_NE(text.find("\"fault_start_s\": null, "), std::string::npos) << text;
  EXPECT_NE(text.find("\"final_mode\": \"DETUMBLE_COARSE\", \"final_mode_reason\": \"\", "
                      "\"fault_declarations\": [], \"days\": [{\"peak_wheel_momentum_nms\": "),
            std::string::npos)
      << text;
  ASSERT_GT(text.size(), 4u);
  EXPECT_EQ(text.substr(text.size() - 4), "}]}\n");
}

TEST(AdcsBagMetrics, UsageErrorsExitTwoAndAnUnreadableBagOne) {
  const Result none = run("adcs_bag_metrics");
  EXPECT_EQ(none.status, 2);
  EXPECT_NE(none.err.find("expected one BAG"), std::string::npos) << none.err;
  const Result flag = run("adcs_bag_metrics x.bag --outt y");
  EXPECT_EQ(flag.status, 2);
  EXPECT_NE(flag.err.find("--outt"), std::string::npos) << flag.err;
  const Result missing = run("adcs_bag_metrics /nonexistent/run.bag");
  EXPECT_EQ(missing.status, 1);
  EXPECT_NE(missing.err.find("/nonexistent/run.bag"), std::string::npos) << missing.err;
}
