#include "pipeline/io/formats.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>

#include "pipeline/core/error.h"
#include "pipeline/io/atomic_file.h"
#include "pipeline/io/json_util.h"
#include "tests/io/test_util.h"

namespace rs {
namespace {

Provenance TestProvenance() { return MakeProvenance("rs-test", "", "{\"k\":1}", {}); }

Trajectory RandomTrajectory(int n) {
  std::mt19937 rng(7);
  std::normal_distribution<double> g(0.0, 3.0);
  Trajectory t;
  for (int i = 0; i < n; ++i) t.push_back({0.1 * i + 1e-4, Se2(g(rng), g(rng), g(rng))});
  return t;
}

TEST(TrajectoryIo, JsonRoundTripIsExact) {
  const std::string dir = TestDir();
  const Trajectory t = RandomTrajectory(50);
  WriteTrajectoryJson(dir + "/t.json", t, TestProvenance());
  const Trajectory back = ReadTrajectoryJson(dir + "/t.json");
  ASSERT_EQ(back.size(), t.size());
  for (size_t i = 0; i < t.size(); ++i) {
    EXPECT_EQ(back[i].t_s, t[i].t_s);
    EXPECT_NEAR(back[i].world_from_robot.x(), t[i].world_from_robot.x(), 1e-12);
    EXPECT_NEAR(back[i].world_from_robot.theta(), t[i].world_from_robot.theta(), 1e-12);
  }
  const Json doc = ReadJsonFile(dir + "/t.json");
  EXPECT_EQ(doc["provenance"]["tool"], "rs-test");
  EXPECT_EQ(doc["schema_version"], 1);
}

TEST(TrajectoryIo, SegmentStartsRoundTripAndAreChecked) {
  const std::string dir = TestDir();
  const Trajectory t = RandomTrajectory(10);
  WriteTrajectoryJson(dir + "/t.json", t, TestProvenance(), {t[3].t_s, t[7].t_s});
  std::vector<double> starts;
  EXPECT_EQ(ReadTrajectoryJson(dir + "/t.json", &starts).size(), t.size());
  EXPECT_EQ(starts, (std::vector<double>{t[3].t_s, t[7].t_s}));
  WriteTrajectoryJson(dir + "/none.json", t, TestProvenance());
  EXPECT_FALSE(ReadJsonFile(dir + "/none.json").contains("segment_starts_s"));
  ReadTrajectoryJson(dir + "/none.json", &starts);
  EXPECT_TRUE(starts.empty());
  auto expect_error = [&](const std::string& starts_json, const std::string& needle) {
    WriteText(dir + "/bad.json", R"({"schema":"radioslam.trajectory","schema_version":1,
      "poses":[[0,0,0,0],[1,1,0,0],[2,2,0,0]], "segment_starts_s": )" +
                                     starts_json + "}");
    EXPECT_NO_THROW(ReadTrajectoryJson(dir + "/bad.json"));  // Only read when asked for.
    try {
      ReadTrajectoryJson(dir + "/bad.json", &starts);
      ADD_FAILURE() << starts_json;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  expect_error("[1.5]", "segment_starts_s[0]: not the time of a pose");
  expect_error("[0]", "segment_starts_s[0]: not the time of a pose after the first");
  expect_error("[2, 1]", "segment_starts_s[1]: not increasing");
  expect_error("[\"x\"]", "segment_starts_s[0]");
}

TEST(TrajectoryIo, SessionNamesRoundTripAndAreChecked) {
  const std::string dir = TestDir();
  const Trajectory t = RandomTrajectory(10);
  WriteTrajectoryJson(dir + "/t.json", t, TestProvenance(), {t[3].t_s, t[7].t_s},
                      {"run1", "run2", "run3"});
  std::vector<double> starts;
  std::vector<std::string> names;
  ReadTrajectoryJson(dir + "/t.json", &starts, &names);
  EXPECT_EQ(names, (std::vector<std::string>{"run1", "run2", "run3"}));
  EXPECT_EQ(SessionOf(starts, t[2].t_s), 0);
  EXPECT_EQ(SessionOf(starts, t[3].t_s), 1);
  EXPECT_EQ(SessionOf(starts, t[9].t_s), 2);
  // Names without starts are read alone too; a file without names gives none.
  ReadTrajectoryJson(dir + "/t.json", nullptr, &names);
  EXPECT_EQ(names.size(), 3u);
  WriteTrajectoryJson(dir + "/none.json", t, TestProvenance(), {t[3].t_s});
  ReadTrajectoryJson(dir + "/none.json", &starts, &names);
  EXPECT_TRUE(names.empty());
  EXPECT_THROW(WriteTrajectoryJson(dir + "/w.json", t, TestProvenance(), {t[3].t_s}, {"a"}),
               std::invalid_argument);
  auto expect_error = [&](const std::string& names_json, const std::string& needle) {
    WriteText(dir + "/bad.json", R"({"schema":"radioslam.trajectory","schema_version":1,
      "poses":[[0,0,0,0],[1,1,0,0],[2,2,0,0]], "segment_starts_s": [1], "session_names": )" +
                                     names_json + "}");
    try {
      ReadTrajectoryJson(dir + "/bad.json", &starts, &names);
      ADD_FAILURE() << names_json;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("bad.json"), std::string::npos) << e.what();
    }
  };
  expect_error(R"(["a"])", "session_names: 1 names, expected 2");
  expect_error(R"(["a", "b", "c"])", "session_names: 3 names, expected 2");
  expect_error(R"(["a", ""])", "session_names[1]: expected a non-empty string");
  expect_error(R"(["a", 3])", "session_names[1]: expected a non-empty string");
  expect_error(R"(["a", "a"])", "session_names[1]: 'a' given twice");
  expect_error(R"("a")", "session_names");
}

TEST(TrajectoryIo, BinaryReadsBackTheSamePosesAsTheJson) {
  const std::string dir = TestDir();
  const Trajectory t = RandomTrajectory(200);
  const std::vector<double> starts_written = {t[50].t_s, t[120].t_s};
  const std::vector<std::string> names_written = {"a", "b", "c"};
  WriteTrajectoryJson(dir + "/t.json", t, TestProvenance(), starts_written, names_written);
  WriteTrajectoryBinary(dir + "/t.bin", t, TestProvenance(), starts_written, names_written);
  std::vector<double> starts_json, starts_bin;
  std::vector<std::string> names_json, names_bin;
  const Trajectory from_json = ReadTrajectoryJson(dir + "/t.json", &starts_json, &names_json);
  const Trajectory from_bin = ReadTrajectoryBinary(dir + "/t.bin", &starts_bin, &names_bin);
  ASSERT_EQ(from_bin.size(), t.size());
  for (size_t i = 0; i < t.size(); ++i) {
    // Bit-identical to the JSON reading (and to what was written).
    EXPECT_EQ(from_bin[i].t_s, from_json[i].t_s);
    EXPECT_EQ(from_bin[i].world_from_robot.x(), from_json[i].world_from_robot.x());
    EXPECT_EQ(from_bin[i].world_from_robot.y(), from_json[i].world_from_robot.y());
    EXPECT_EQ(from_bin[i].world_from_robot.theta(), from_json[i].world_from_robot.theta());
    EXPECT_EQ(from_bin[i].world_from_robot.x(), t[i].world_from_robot.x());
  }
  EXPECT_EQ(starts_bin, starts_written);
  EXPECT_EQ(names_bin, names_written);
  EXPECT_EQ(starts_json, starts_bin);
  // 17-byte magic line, one header line, 32 bytes per pose: far below the JSON text.
  const std::string bytes = ReadFileToString(dir + "/t.bin");
  const size_t header_end = bytes.find('\n', 17);
  EXPECT_EQ(bytes.substr(0, 17), "radioslam.binary\n");
  EXPECT_EQ(bytes.size() - header_end - 1, 200u * 32u);
  const Json header = Json::parse(bytes.substr(17, header_end - 17));
  EXPECT_EQ(header["schema"], "radioslam.trajectory_binary");
  EXPECT_EQ(header["num_poses"], 200);
  EXPECT_EQ(header["provenance"]["tool"], "rs-test");
  // ReadTrajectory picks the reader by content.
  EXPECT_TRUE(IsBinaryFile(dir + "/t.bin"));
  EXPECT_FALSE(IsBinaryFile(dir + "/t.json"));
  EXPECT_EQ(ReadTrajectory(dir + "/t.bin").back().t_s, t.back().t_s);
  EXPECT_EQ(ReadTrajectory(dir + "/t.json").back().t_s, t.back().t_s);
}

TEST(TrajectoryIo, BadOrTruncatedBinaryIsAnInputErrorNamingTheFile) {
  const std::string dir = TestDir();
  Trajectory t;
  for (int i = 0; i < 3; ++i) t.push_back({1.0 * i, Se2(i, 0.0, 0.0)});
  WriteTrajectoryBinary(dir + "/good.bin", t, TestProvenance(), {1.0});
  const std::string good = ReadFileToString(dir + "/good.bin");
  const size_t body = good.find('\n', 17) + 1;
  auto expect_error = [&](const std::string& bytes, const std::string& needle) {
    WriteText(dir + "/bad.bin", bytes);
    try {
      std::vector<double> starts;
      ReadTrajectory(dir + "/bad.bin", &starts);
      ADD_FAILURE() << needle;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("bad.bin"), std::string::npos) << e.what();
    }
  };
  expect_error(good.substr(0, good.size() - 5), "truncated file");
  expect_error(good.substr(0, body + 32), "body holds 32 bytes, num_poses 3 needs 96");
  expect_error(good + "x", "body holds 97 bytes");
  expect_error(good.substr(0, 30), "the header line has no end");
  std::string header = good.substr(0, body);
  auto replaced = [&](const std::string& from, const std::string& to) {
    std::string h = header;
    h.replace(h.find(from), from.size(), to);
    return h + good.substr(body);
  };
  expect_error(replaced("\"schema_version\":1", "\"schema_version\":2"), "schema_version: 2");
  expect_error(replaced("trajectory_binary", "trajectory_binarx"), "schema: expected");
  expect_error(replaced("float64 little-endian", "float32 little-endian"), "record: expected");
  expect_error(replaced("\"num_poses\":3", "\"num_poses\":0"), "num_poses");
  expect_error(replaced("{", "{{"), "header: invalid JSON");
  expect_error(replaced("[1.0]", "[1.5]"), "segment_starts_s[0]: not the time of a pose");
  // A NaN and a time that does not increase, written into the body.
  std::string nan_body = good;
  const double nan = std::nan("");
  std::memcpy(&nan_body[body + 32 + 8], &nan, 8);
  expect_error(nan_body, "pose 1: column 1 (x_m) is not finite");
  std::string backwards = good;
  const double zero = 0.0;
  std::memcpy(&backwards[body + 64], &zero, 8);
  expect_error(backwards, "pose 2: time does not increase");
  // A JSON file that is not a trajectory still goes to the JSON reader.
  expect_error("{\"schema\":\"radioslam.other\",\"schema_version\":1}", "schema: expected");
}

TEST(TrajectoryIo, SessionStartsMapOntoAnotherTrajectory) {
  Trajectory t;
  for (int i = 0; i < 10; ++i) t.push_back({1.0 * i, Se2()});
  // Sessions start at 2.5 (no pose then: the next pose, 3, starts it), 5 and 6; the session
  // of [5, 6) has no pose of a trajectory without t = 5.
  Trajectory thin;
  for (double s : {0.0, 1.0, 3.0, 4.0, 6.0, 9.0}) thin.push_back({s, Se2()});
  std::vector<std::string> names;
  const std::vector<double> starts =
      SessionStartsOn(thin, {2.5, 5.0, 6.0}, {"a", "b", "c", "d"}, &names);
  EXPECT_EQ(starts, (std::vector<double>{3.0, 6.0}));
  EXPECT_EQ(names, (std::vector<std::string>{"a", "b", "d"}));
  EXPECT_TRUE(SessionStartsOn(t, {}, {}, &names).empty());
  EXPECT_TRUE(names.empty());
}

TEST(TrajectoryIo, TumRoundTripKeepsYaw) {
  const std::string dir = TestDir();
  const Trajectory t = RandomTrajectory(30);
  WriteTrajectoryTum(dir + "/t.tum", t);
  const Trajectory back = ReadTrajectoryTum(dir + "/t.tum");
  ASSERT_EQ(back.size(), t.size());
  for (size_t i = 0; i < t.size(); ++i) {
    EXPECT_NEAR(back[i].world_from_robot.y(), t[i].world_from_robot.y(), 1e-8);
    EXPECT_NEAR(NormalizeAngle(back[i].world_from_robot.theta() - t[i].world_from_robot.theta()),
                0.0, 1e-8);
  }
}

TEST(TrajectoryIo, RejectsWrongSchemaAndBadPoses) {
  const std::string dir = TestDir();
  WriteText(dir + "/a.json", R"({"schema":"radioslam.constraints","schema_version":1})");
  EXPECT_THROW(ReadTrajectoryJson(dir + "/a.json"), InputError);
  WriteText(dir + "/b.json", R"({"schema":"radioslam.trajectory","schema_version":1,
    "poses":[[0,1,2,3],[1,"x",2,3]]})");
  try {
    ReadTrajectoryJson(dir + "/b.json");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("poses[1][1]"), std::string::npos) << e.what();
  }
  WriteText(dir + "/c.json", "{\"schema\": \n oops");
  try {
    ReadTrajectoryJson(dir + "/c.json");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 2);
  }
  WriteText(dir + "/d.tum", "0 1 2 0 0 0 0 1\n1 1 2 0 0 0\n");
  try {
    ReadTrajectoryTum(dir + "/d.tum");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 2);
  }
}

TEST(RadioIo, RoundTrip) {
  const std::string dir = TestDir();
  std::vector<RadioScan> scans(2);
  scans[0] = {1.5,
              Technology::kWifi,
              "phone0",
              {{"aa:bb:cc:dd:ee:01", -61.0}, {"aa:bb:cc:dd:ee:02", -80.5}}};
  scans[1] = {2.5, Technology::kLte, "phone3", {{"lte:1300:17", -97.0}}};
  WriteRadioScansJson(dir + "/f.json", scans, TestProvenance());
  const auto back = ReadRadioScansJson(dir + "/f.json");
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[1].technology, Technology::kLte);
  EXPECT_EQ(back[0].device, "phone0");
  ASSERT_EQ(back[0].readings.size(), 2u);
  EXPECT_EQ(back[0].readings[1].transmitter_id, "aa:bb:cc:dd:ee:02");
  EXPECT_DOUBLE_EQ(back[0].readings[1].rss_dbm, -80.5);
}

TEST(RadioIo, StreamedReaderChecksEveryEntryWithItsIndex) {
  const std::string dir = TestDir();
  const std::string head = R"({"schema":"radioslam.fingerprints","schema_version":1,)";
  const std::string ok = R"({"t_s":1,"technology":"wifi","device":"p","rss_dbm":{"a":-50}})";
  auto expect_error = [&](const std::string& body, const std::string& needle) {
    WriteText(dir + "/bad.json", head + body + "}");
    try {
      ReadRadioScansJson(dir + "/bad.json");
      ADD_FAILURE() << body;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  expect_error(R"("scans":[)" + ok + ",3]", "scans[1]: expected an object");
  expect_error(R"("scans":[)" + ok + "," + ok + ",[1]]", "scans[2]: expected an object");
  expect_error(R"("scans":[)" + ok + R"(,{"t_s":2,"technology":"bt","device":"p","rss_dbm":{}}])",
               "scans[1].technology");
  expect_error(R"("scans":{"x":)" + ok + "}", "scans: expected");
  expect_error(R"("other":[)" + ok + "]", "scans");
  // Objects inside a scan (rss_dbm) and other top-level lists are not taken for scans.
  WriteText(dir + "/ok.json", head + R"("notes":[{"t_s":0}],"scans":[)" + ok + "," + ok + "]}");
  const auto scans = ReadRadioScansJson(dir + "/ok.json");
  ASSERT_EQ(scans.size(), 2u);
  EXPECT_EQ(scans[1].readings.at(0).transmitter_id, "a");
  EXPECT_EQ(scans[1].readings.at(0).rss_dbm, -50.0);
}

TEST(ConstraintsIo, RoundTripBothTypes) {
  const std::string dir = TestDir();
  Constraint a;
  a.type = Constraint::Type::kSe2;
  a.t_i_s = 1.0;
  a.t_j_s = 2.0;
  a.i_from_j = Se2(0.4, -0.1, 0.2);
  a.information = Eigen::Matrix3d::Identity() * 25.0;
  a.information(0, 2) = a.information(2, 0) = 1.5;
  a.source = "icp";
  Constraint b;
  b.type = Constraint::Type::kDistance;
  b.t_i_s = 3.0;
  b.t_j_s = 900.0;
  b.distance_m = 4.2;
  b.sigma_m = 2.5;
  b.source = "wifi";
  b.attributes = {{"similarity", 0.81}};
  Constraint w = b;
  w.form = DistanceForm::kWithin;
  WriteConstraintsJson(dir + "/c.json", {a, b, w}, TestProvenance(), R"({"num_candidates": 7})");
  const auto back = ReadConstraintsJson(dir + "/c.json");
  ASSERT_EQ(back.size(), 3u);
  EXPECT_EQ(back[1].form, DistanceForm::kGaussian);
  EXPECT_EQ(back[2].form, DistanceForm::kWithin);
  std::string text = ReadFileToString(dir + "/c.json");
  text.replace(text.find("\"within\""), 8, "\"above\"");
  WriteText(dir + "/bad.json", text);
  EXPECT_THROW(ReadConstraintsJson(dir + "/bad.json"), InputError);
  EXPECT_NEAR(back[0].i_from_j.theta(), 0.2, 1e-12);
  EXPECT_DOUBLE_EQ(back[0].information(2, 0), 1.5);
  EXPECT_EQ(back[1].type, Constraint::Type::kDistance);
  EXPECT_DOUBLE_EQ(back[1].sigma_m, 2.5);
  ASSERT_EQ(back[1].attributes.size(), 1u);
  EXPECT_DOUBLE_EQ(back[1].attributes[0].second, 0.81);
  EXPECT_EQ(ReadJsonFile(dir + "/c.json")["num_candidates"], 7);
}

TEST(ScanIo, RoundTripThroughPly) {
  const std::string dir = TestDir();
  LaserScan scan;
  scan.t_s = 4.0;
  scan.angle_min_rad = -2.0;
  scan.angle_increment_rad = 0.01;
  scan.range_min_m = 0.1;
  scan.range_max_m = 20.0;
  scan.robot_from_sensor = Se2(0.2, 0.0, 0.0);
  for (int k = 0; k < 400; ++k) scan.ranges_m.push_back(k % 7 == 0 ? 0.0f : 1.0f + 0.01f * k);
  const ScanPoints pts = ToPoints(scan);
  EXPECT_EQ(pts.p_in_sensor.size(), 400u - 58u);  // Beams 0, 7, ..., 399: no return.
  WriteScans(dir + "/s.json", dir + "/s.ply", {pts, pts}, TestProvenance());
  const auto back = ReadScans(dir + "/s.json", dir + "/s.ply");
  ASSERT_EQ(back.size(), 2u);
  ASSERT_EQ(back[1].p_in_sensor.size(), pts.p_in_sensor.size());
  EXPECT_EQ(back[1].beam[5], pts.beam[5]);
  EXPECT_FLOAT_EQ(back[1].p_in_sensor[9].y(), pts.p_in_sensor[9].y());
  EXPECT_NEAR(back[0].robot_from_sensor.x(), 0.2, 1e-12);
  // Truncated PLY body.
  std::string ply = ReadFileToString(dir + "/s.ply");
  WriteText(dir + "/s.ply", ply.substr(0, ply.size() - 5));
  EXPECT_THROW(ReadScans(dir + "/s.json", dir + "/s.ply"), InputError);
}

}  // namespace
}  // namespace rs
