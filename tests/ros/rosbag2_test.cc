// ROS 2 bags: CDR and MCAP byte fixtures laid out by hand from the format documents, bags
// written by Rosbag2Writer (sqlite3, MCAP plain / zstd / lz4), odometry from tf, the laser
// mount from tf_static, MultiEchoLaserScan echoes, missing topics, and the Intel campaign.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "pipeline/core/error.h"
#include "pipeline/io/config.h"
#include "pipeline/ros/rosbag_campaign.h"
#include "tests/io/test_util.h"

namespace rs {
namespace {

namespace fs = std::filesystem;

// Little-endian byte building for the fixtures.
struct Bytes {
  std::vector<uint8_t> b;
  Bytes& u8(uint8_t v) { return Raw(&v, 1); }
  Bytes& u16(uint16_t v) { return Raw(&v, 2); }
  Bytes& u32(uint32_t v) { return Raw(&v, 4); }
  Bytes& i32(int32_t v) { return Raw(&v, 4); }
  Bytes& u64(uint64_t v) { return Raw(&v, 8); }
  Bytes& f32(float v) { return Raw(&v, 4); }
  Bytes& f64(double v) { return Raw(&v, 8); }
  Bytes& str(const std::string& s) {  // MCAP string: u32 length + bytes.
    u32(static_cast<uint32_t>(s.size()));
    return Raw(s.data(), s.size());
  }
  Bytes& Raw(const void* p, size_t n) {
    const auto* c = static_cast<const uint8_t*>(p);
    b.insert(b.end(), c, c + n);
    return *this;
  }
  Bytes& Record(uint8_t op, const Bytes& content) {
    u8(op).u64(content.b.size());
    return Raw(content.b.data(), content.b.size());
  }
};

// sensor_msgs/LaserScan in CDR, laid out by hand (XCDR1, little endian): offsets count from
// the byte after the 4-byte encapsulation header.
Bytes LaserScanCdr() {
  Bytes m;
  m.u8(0x00).u8(0x01).u8(0x00).u8(0x00);  // CDR_LE, options 0.
  m.i32(7).u32(250000000);                // header.stamp: 7.25 s          (offset 0..7)
  m.u32(6).Raw("laser", 6);               // frame_id: length with NUL     (8..17)
  m.u8(0).u8(0);                          // pad to 4                      (18..19)
  for (float f : {-1.5f, 1.5f, 1.5f, 0.0f, 0.1f, 0.2f, 30.0f}) m.f32(f);  // (20..47)
  m.u32(3).f32(1.0f).f32(2.5f).f32(40.0f);                                // ranges
  m.u32(0);                                                               // intensities
  return m;
}

TEST(Cdr, LaserScanMatchesHandLaidBytes) {
  const Bytes fixture = LaserScanCdr();
  const RosLaserScan s = DecodeLaserScan(Wire::kCdr, fixture.b.data(), fixture.b.size());
  EXPECT_EQ(s.header.stamp_ns, 7250000000LL);
  EXPECT_EQ(s.header.frame_id, "laser");
  EXPECT_FLOAT_EQ(s.geometry.angle_min, -1.5f);
  EXPECT_FLOAT_EQ(s.geometry.angle_increment, 1.5f);
  EXPECT_FLOAT_EQ(s.geometry.range_max, 30.0f);
  ASSERT_EQ(s.ranges.size(), 3u);
  EXPECT_FLOAT_EQ(s.ranges[1], 2.5f);
  EXPECT_TRUE(s.intensities.empty());
  EXPECT_EQ(EncodeLaserScan(Wire::kCdr, s), fixture.b);  // The encoder lays the same bytes.
  // Big-endian CDR (encapsulation 00 00) of the stamp and frame decodes to the same header.
  Bytes be;
  be.u8(0).u8(0).u8(0).u8(0);
  be.u8(0).u8(0).u8(0).u8(7).u8(0x0E).u8(0xE6).u8(0xB2).u8(0x80);  // 7 s, 250000000 ns.
  be.u8(0).u8(0).u8(0).u8(2).Raw("l", 2).u8(0).u8(0);
  for (int i = 0; i < 7; ++i) be.u32(0);
  be.u32(0).u32(0);
  const RosLaserScan b = DecodeLaserScan(Wire::kCdr, be.b.data(), be.b.size());
  EXPECT_EQ(b.header.stamp_ns, 7250000000LL);
  EXPECT_EQ(b.header.frame_id, "l");
  // Truncated, or a sequence count past the end: WireError, not a crash.
  for (size_t n : {size_t{0}, size_t{3}, size_t{20}, fixture.b.size() - 1}) {
    EXPECT_THROW(DecodeLaserScan(Wire::kCdr, fixture.b.data(), n), WireError) << n;
  }
  Bytes huge = fixture;
  std::memset(huge.b.data() + 4 + 48, 0xFF, 4);  // ranges count 2^32 - 1.
  EXPECT_THROW(DecodeLaserScan(Wire::kCdr, huge.b.data(), huge.b.size()), WireError);
}

TEST(Cdr, OdometryDoublesAreAlignedToEight) {
  RosOdometry o;
  o.header.stamp_ns = 1500000001;
  o.header.frame_id = "odom";      // 4 + 5 bytes at offset 8 -> ends at 17.
  o.child_frame_id = "base_link";  // length at 20, 10 bytes -> ends at 34.
  o.pose.x = 1.25;                 // pose at 40 (aligned to 8).
  o.pose.qz = std::sin(0.3);
  o.pose.qw = std::cos(0.3);
  const std::vector<uint8_t> b = EncodeOdometry(Wire::kCdr, o);
  double x = 0;
  std::memcpy(&x, b.data() + 4 + 40, 8);
  EXPECT_EQ(x, 1.25);
  // pose 7, pose covariance 36, twist 6, twist covariance 36 doubles.
  EXPECT_EQ(b.size(), 4u + 40u + 8u * (7 + 36 + 6 + 36));
  const RosOdometry back = DecodeOdometry(Wire::kCdr, b.data(), b.size());
  EXPECT_EQ(back.header.stamp_ns, 1500000001);
  EXPECT_EQ(back.child_frame_id, "base_link");
  EXPECT_NEAR(back.pose.yaw_rad(), 0.6, 1e-12);
  // ROS 1: no encapsulation, no padding, header seq first, strings without NUL.
  const std::vector<uint8_t> r1 = EncodeOdometry(Wire::kRos1, o);
  EXPECT_EQ(r1.size(), 12u + 4 + 4 + 4 + 9 + 8u * (7 + 36 + 6 + 36));
  EXPECT_EQ(DecodeOdometry(Wire::kRos1, r1.data(), r1.size()).pose.x, 1.25);
}

// A minimal MCAP file laid out from https://mcap.dev/spec: magic, Header, Schema, Channel,
// one Message, DataEnd, Footer, magic.
Bytes McapFixture(const Bytes& payload) {
  const uint8_t magic[8] = {0x89, 'M', 'C', 'A', 'P', 0x30, '\r', '\n'};
  Bytes f;
  f.Raw(magic, 8);
  f.Record(0x01, Bytes().str("ros2").str("hand"));  // Header
  f.Record(0x03, Bytes().u16(1).str("sensor_msgs/msg/LaserScan").str("ros2msg").str(""));
  f.Record(0x04, Bytes().u16(3).u16(1).str("/scan").str("cdr").u32(0));  // Channel
  Bytes msg;
  msg.u16(3).u32(0).u64(9000000000ULL).u64(9000000000ULL).Raw(payload.b.data(), payload.b.size());
  f.Record(0x05, msg);                           // Message
  f.Record(0x0F, Bytes().u32(0));                // DataEnd
  f.Record(0x02, Bytes().u64(0).u64(0).u32(0));  // Footer
  f.Raw(magic, 8);
  return f;
}

void WriteBytes(const std::string& path, const std::vector<uint8_t>& b) {
  std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(b.data()), b.size());
}

TEST(Mcap, ReadsHandLaidFile) {
  const std::string dir = TestDir();
  WriteBytes(dir + "/hand.mcap", McapFixture(LaserScanCdr()).b);
  std::unique_ptr<BagReader> bag = OpenRosbag2(dir + "/hand.mcap");
  int n = 0;
  bag->Read({"/scan"}, [&](const BagMessage& m) {
    ++n;
    EXPECT_EQ(m.record_time_ns, 9000000000LL);
    EXPECT_EQ(m.topic->type, "sensor_msgs/LaserScan");
    EXPECT_EQ(DecodeLaserScan(bag->wire(), m.data, m.size).ranges.size(), 3u);
  });
  EXPECT_EQ(n, 1);
  ASSERT_EQ(bag->Topics().size(), 1u);
  EXPECT_EQ(bag->Topics()[0].name, "/scan");

  // Bad magic, a file cut short, and a record length past the end are InputErrors.
  std::vector<uint8_t> b = McapFixture(LaserScanCdr()).b;
  b[1] = 'X';
  WriteBytes(dir + "/magic.mcap", b);
  EXPECT_THROW(OpenRosbag2(dir + "/magic.mcap"), InputError);
  b = McapFixture(LaserScanCdr()).b;
  b.resize(b.size() - 40);
  WriteBytes(dir + "/cut.mcap", b);
  EXPECT_THROW(OpenRosbag2(dir + "/cut.mcap")->Read({"/scan"}, [](const BagMessage&) {}),
               InputError);
}

// A campaign with odometry, ground truth and scans at 10 Hz.
Campaign SampleCampaign() {
  Campaign c;
  c.robot_from_lidar = Se2(0.25, -0.05, 0.1);
  for (int i = 0; i < 50; ++i) {
    const double t_s = 1700000000.0 + 0.1 * i;
    c.odometry.push_back({t_s, Se2(0.1 * i, 0.02 * i, 0.01 * i)});
    c.ground_truth.push_back({t_s + 0.05, Se2(0.11 * i, 0.0, -0.01 * i)});
    LaserScan s;
    s.t_s = t_s + 0.02;
    s.angle_min_rad = -M_PI / 2;
    s.angle_increment_rad = M_PI / 180;
    s.range_min_m = 0.1;
    s.range_max_m = 30.0;
    for (int k = 0; k < 181; ++k) s.ranges_m.push_back(1.0f + 0.01f * static_cast<float>(k + i));
    c.scans.push_back(s);
  }
  return c;
}

void ExpectSameCampaign(const Campaign& a, const Campaign& b) {
  ASSERT_EQ(a.odometry.size(), b.odometry.size());
  ASSERT_EQ(a.ground_truth.size(), b.ground_truth.size());
  ASSERT_EQ(a.scans.size(), b.scans.size());
  for (size_t i = 0; i < a.odometry.size(); ++i) {
    ASSERT_NEAR(a.odometry[i].t_s, b.odometry[i].t_s, 1e-6) << i;
    ASSERT_NEAR(a.odometry[i].world_from_robot.x(), b.odometry[i].world_from_robot.x(), 1e-9);
    ASSERT_NEAR(a.odometry[i].world_from_robot.y(), b.odometry[i].world_from_robot.y(), 1e-9);
    ASSERT_NEAR(a.odometry[i].world_from_robot.theta(), b.odometry[i].world_from_robot.theta(),
                1e-9);
  }
  for (size_t i = 0; i < a.ground_truth.size(); ++i) {
    ASSERT_NEAR(a.ground_truth[i].t_s, b.ground_truth[i].t_s, 1e-6) << i;
    ASSERT_NEAR(a.ground_truth[i].world_from_robot.x(), b.ground_truth[i].world_from_robot.x(),
                1e-9);
  }
  for (size_t i = 0; i < a.scans.size(); ++i) {
    ASSERT_NEAR(a.scans[i].t_s, b.scans[i].t_s, 1e-6) << i;
    ASSERT_NEAR(a.scans[i].angle_min_rad, b.scans[i].angle_min_rad, 1e-6);
    ASSERT_NEAR(a.scans[i].angle_increment_rad, b.scans[i].angle_increment_rad, 1e-7);
    ASSERT_EQ(a.scans[i].ranges_m, b.scans[i].ranges_m) << i;
  }
  EXPECT_NEAR(a.robot_from_lidar.x(), b.robot_from_lidar.x(), 1e-9);
  EXPECT_NEAR(a.robot_from_lidar.y(), b.robot_from_lidar.y(), 1e-9);
  EXPECT_NEAR(a.robot_from_lidar.theta(), b.robot_from_lidar.theta(), 1e-9);
}

TEST(Rosbag2, WrittenBagsReadBackInEveryStorage) {
  const std::string dir = TestDir();
  const Campaign c = SampleCampaign();
  RosbagOptions o;
  o.ground_truth_topic = "/ground_truth";
  for (const auto& [storage, compression] : std::vector<std::pair<std::string, std::string>>{
           {"sqlite3", ""}, {"mcap", ""}, {"mcap", "zstd"}, {"mcap", "lz4"}}) {
    SCOPED_TRACE(storage + " " + compression);
    const std::string bag = dir + "/run_" + storage + compression;
    WriteCampaignRosbag2(c, bag, storage, compression);
    ParseCounts counts;
    const Campaign back = ReadRosbag(bag, o, &counts);
    EXPECT_EQ(back.name, "run_" + storage + compression);
    ExpectSameCampaign(c, back);
    EXPECT_EQ(counts.at("rosbag.laser_mount:tf_static"), 1);  // Not the config's zero mount.
    // The storage file alone and metadata.yaml open the same bag.
    const std::string file =
        bag + "/run_" + storage + compression + (storage == "mcap" ? "_0.mcap" : "_0.db3");
    ExpectSameCampaign(c, ReadRosbag(file, o));
    ExpectSameCampaign(c, ReadRosbag(bag + "/metadata.yaml", o));
  }
}

TEST(Rosbag2, RadioCsvBesideTheBagDirectory) {
  const std::string dir = TestDir();
  WriteCampaignRosbag2(SampleCampaign(), dir + "/bag", "mcap", "zstd");
  WriteText(dir + "/bag/phone.csv",
            "timestamp,BSSID,SSID,level,frequency\n"
            "1700000002000,aa:bb:cc:dd:ee:01,x,-50,2412\n");
  ParseOptions o;
  o.format = "rosbag";
  o.radio_csv.wifi_files = {"phone.csv"};
  o.Check();
  const Campaign c = LoadRosbagCampaign(dir + "/bag", o);
  ASSERT_EQ(c.radio.size(), 1u);
  EXPECT_NEAR(c.radio[0].t_s, 1700000002.0, 1e-6);
  const std::vector<std::string> files = CampaignInputFiles(dir + "/bag", o);
  ASSERT_EQ(files.size(), 3u);  // metadata.yaml, the .mcap and phone.csv.
  EXPECT_EQ(fs::path(files[1]).filename(), "metadata.yaml");
  EXPECT_EQ(CampaignInputFiles(dir + "/bag/metadata.yaml", o), files);
}

// A bag as a robot without an Odometry topic records it: odom -> base_link on /tf, the
// laser mount on /tf_static (through an intermediate frame), a MultiEchoLaserScan.
std::string WriteTfBag(const std::string& dir, const std::string& storage) {
  Rosbag2Writer w(dir, storage);
  w.AddTopic("/tf", "tf2_msgs/msg/TFMessage");
  w.AddTopic("/tf_static", "tf2_msgs/msg/TFMessage");
  w.AddTopic("/echoes", "sensor_msgs/msg/MultiEchoLaserScan");
  w.AddTopic("/imu", "sensor_msgs/msg/Imu");
  RosTransform to_mast, to_laser;
  to_mast.header.frame_id = "base_link";
  to_mast.child_frame_id = "mast";
  to_mast.transform.x = 0.2;
  to_mast.transform.z = 0.5;
  to_mast.transform.qz = std::sin(M_PI / 4);  // 90 deg.
  to_mast.transform.qw = std::cos(M_PI / 4);
  to_laser.header.frame_id = "mast";
  to_laser.child_frame_id = "laser";
  to_laser.transform.x = 0.1;  // 0.1 m along the mast's x = the base's y.
  w.Write("/tf_static", 0, EncodeTfMessage(Wire::kCdr, {to_mast, to_laser}));
  for (int i = 0; i < 20; ++i) {
    const int64_t t_ns = 1000000000LL + 50000000LL * i;
    RosTransform odom, other;
    odom.header.stamp_ns = t_ns;
    odom.header.frame_id = "odom";
    odom.child_frame_id = "base_link";
    odom.transform.x = 0.05 * i;
    odom.transform.qz = std::sin(0.01 * i);
    odom.transform.qw = std::cos(0.01 * i);
    other = odom;
    other.header.frame_id = "map";
    other.child_frame_id = "odom";
    w.Write("/tf", t_ns, EncodeTfMessage(Wire::kCdr, {other, odom}));
    if (i % 2 == 0) {
      RosMultiEchoLaserScan s;
      s.header.stamp_ns = t_ns + 1;
      s.header.frame_id = "laser";
      s.geometry.angle_min = -1.0f;
      s.geometry.angle_increment = 0.5f;
      s.geometry.range_min = 0.1f;
      s.geometry.range_max = 20.0f;
      s.ranges = {{1.0f, 2.0f}, {}, {3.0f, 4.0f, 5.0f}};
      s.intensities = {{10.0f, 20.0f}, {}, {7.0f, 9.0f, 8.0f}};
      w.Write("/echoes", t_ns + 1, EncodeMultiEchoLaserScan(Wire::kCdr, s));
    }
    w.Write("/imu", t_ns, {0, 1, 0, 0});
  }
  w.Close();
  return dir;
}

TEST(Rosbag2, OdometryFromTfAndMountFromTfStatic) {
  const std::string dir = TestDir();
  for (const std::string storage : {"sqlite3", "mcap"}) {
    const std::string bag = WriteTfBag(dir + "/" + storage, storage);
    RosbagOptions o;
    o.scan_topic = "/echoes";
    ParseCounts counts;
    Campaign c = ReadRosbag(bag, o, &counts);
    EXPECT_EQ(counts.at("rosbag.odometry_source:tf"), 1);
    ASSERT_EQ(c.odometry.size(), 20u);  // The map -> odom transforms are not odometry.
    EXPECT_NEAR(c.odometry[10].t_s, 1.5, 1e-9);
    EXPECT_NEAR(c.odometry[10].world_from_robot.x(), 0.5, 1e-12);
    EXPECT_NEAR(c.odometry[10].world_from_robot.theta(), 0.2, 1e-12);
    // base_from_laser = (0.2, 0, 90 deg) * (0.1, 0, 0) = (0.2, 0.1, 90 deg).
    EXPECT_NEAR(c.robot_from_lidar.x(), 0.2, 1e-12);
    EXPECT_NEAR(c.robot_from_lidar.y(), 0.1, 1e-12);
    EXPECT_NEAR(c.robot_from_lidar.theta(), M_PI / 2, 1e-12);
    ASSERT_EQ(c.scans.size(), 10u);
    EXPECT_NEAR(c.scans[0].robot_from_sensor.y(), 0.1, 1e-12);
    EXPECT_FLOAT_EQ(c.scans[0].ranges_m[0], 1.0f);
    EXPECT_TRUE(std::isnan(c.scans[0].ranges_m[1]));  // No echo: no return.
    EXPECT_FLOAT_EQ(c.scans[0].ranges_m[2], 3.0f);
    o.multi_echo = "strongest";
    c = ReadRosbag(bag, o);
    EXPECT_FLOAT_EQ(c.scans[0].ranges_m[0], 2.0f);
    EXPECT_FLOAT_EQ(c.scans[0].ranges_m[2], 4.0f);
    o.multi_echo = "last";
    EXPECT_FLOAT_EQ(ReadRosbag(bag, o).scans[3].ranges_m[2], 5.0f);
    // The config's mount when asked for; no odom frame -> no odometry.
    o.laser_mount = "config";
    o.robot_from_laser = {0.3, 0.0, 0.0};
    EXPECT_NEAR(ReadRosbag(bag, o).robot_from_lidar.x(), 0.3, 1e-12);
    o.odom_frame = "world";
    EXPECT_THROW(ReadRosbag(bag, o), InputError);
  }
}

std::string ErrorOf(const std::string& bag, const RosbagOptions& o) {
  try {
    ReadRosbag(bag, o);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Rosbag2, MissingTopicsListTheBagsTopics) {
  const std::string dir = TestDir();
  const std::string bag = WriteTfBag(dir + "/bag", "mcap");
  RosbagOptions o;
  o.scan_topic = "/scna";
  const std::string e = ErrorOf(bag, o);
  EXPECT_NE(e.find("scan topic '/scna' is not in the bag"), std::string::npos) << e;
  EXPECT_NE(e.find("/echoes (sensor_msgs/MultiEchoLaserScan)"), std::string::npos) << e;
  EXPECT_NE(e.find("/imu (sensor_msgs/Imu)"), std::string::npos) << e;
  o.scan_topic = "/echoes";
  o.odometry_source = "topic";
  EXPECT_NE(ErrorOf(bag, o).find("odometry topic '/odom' is not in the bag"), std::string::npos);
  o.odometry_source = "auto";
  o.ground_truth_topic = "/truth";
  EXPECT_NE(ErrorOf(bag, o).find("ground truth topic '/truth'"), std::string::npos);
  o.ground_truth_topic = "/imu";  // Present, but not nav_msgs/Odometry.
  EXPECT_NE(ErrorOf(bag, o).find("expected nav_msgs/Odometry, found sensor_msgs/Imu"),
            std::string::npos);
  o = RosbagOptions();
  o.scan_topic = "/echoes";
  o.laser_mount = "tf_static";
  o.base_frame = "chassis";
  EXPECT_NE(ErrorOf(bag, o).find("no 'odom' -> 'chassis' transforms"), std::string::npos);
  EXPECT_NE(ErrorOf(dir + "/nothing", o).find("bag not found"), std::string::npos);
  fs::create_directories(dir + "/empty");
  EXPECT_NE(ErrorOf(dir + "/empty", o).find("without metadata.yaml"), std::string::npos);
  WriteText(dir + "/junk.db3", "not sqlite");
  EXPECT_THROW(ReadRosbag(dir + "/junk.db3", o), InputError);
}

// rs-parse itself: a mistyped scan topic exits 2 with the bag's topics and writes no output;
// the defaults of configs/rosbag.yaml read the tf-only bag with nothing typed in but the topic.
TEST(Rosbag2, RsParseExitsTwoOnAMissingTopic) {
  const std::string dir = TestDir();
  const std::string bag = WriteTfBag(dir + "/bag", "sqlite3");
  const std::string parse = std::string(RS_BINARY_DIR) + "/bin/rs-parse";
  const std::string config = std::string(RS_SOURCE_DIR) + "/configs/rosbag.yaml";
  const std::string cmd = parse + " --campaign " + bag + " --config " + config + " --out " + dir +
                          "/parsed 2>" + dir + "/stderr.txt";
  const int status = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 2);
  EXPECT_FALSE(fs::exists(dir + "/parsed/odometry.json"));
  std::ifstream err(dir + "/stderr.txt");
  const std::string text((std::istreambuf_iterator<char>(err)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("scan topic '/scan' is not in the bag; its topics: /echoes "
                      "(sensor_msgs/MultiEchoLaserScan), /imu (sensor_msgs/Imu), /tf "
                      "(tf2_msgs/TFMessage), /tf_static (tf2_msgs/TFMessage)"),
            std::string::npos)
      << text;
  WriteText(dir + "/echoes.yaml", "parse:\n  format: rosbag\n  rosbag: {scan_topic: /echoes}\n");
  const std::string ok = parse + " --campaign " + bag + " --config " + dir + "/echoes.yaml --out " +
                         dir + "/parsed 2>" + dir + "/stderr.txt";
  EXPECT_EQ(std::system(ok.c_str()), 0);
  EXPECT_TRUE(fs::exists(dir + "/parsed/odometry.json"));
  EXPECT_TRUE(fs::exists(dir + "/parsed/scans.json"));
}

// The Intel campaign (CARMEN log) written as ROS 2 bags reads back as the campaign itself, so
// every stage after rs-parse gives the CARMEN run's results.
TEST(Rosbag2, IntelCampaignThroughDb3AndMcap) {
  const std::string log =
      std::string(RS_SOURCE_DIR) + "/../shared/datasets/carmen-corrected/intel-corrected.log.gz";
  if (!fs::exists(log)) GTEST_SKIP() << "dataset not available: " << log;
  const ParseOptions carmen =
      LoadOptions<ParseOptions>(std::string(RS_SOURCE_DIR) + "/configs/carmen.yaml", "parse");
  const Campaign real = LoadCampaign(log, carmen);
  ASSERT_GT(real.scans.size(), 800u);
  const std::string dir = TestDir();
  ParseOptions ros =
      LoadOptions<ParseOptions>(std::string(RS_SOURCE_DIR) + "/configs/rosbag.yaml", "parse");
  ros.rosbag.ground_truth_topic = "/ground_truth";
  ros.rosbag.scan_topic = "/scan";
  for (const auto& [storage, compression] :
       std::vector<std::pair<std::string, std::string>>{{"sqlite3", ""}, {"mcap", "zstd"}}) {
    SCOPED_TRACE(storage);
    WriteCampaignRosbag2(real, dir + "/intel_" + storage, storage, compression);
    const Campaign back = LoadRosbagCampaign(dir + "/intel_" + storage, ros);
    ExpectSameCampaign(real, back);
    // The same doubles, not nearly: rs-parse gives both the canonical (float32) geometry.
    for (size_t i = 0; i < real.scans.size(); ++i) {
      ASSERT_EQ(back.scans[i].angle_min_rad, real.scans[i].angle_min_rad) << i;
      ASSERT_EQ(back.scans[i].angle_increment_rad, real.scans[i].angle_increment_rad) << i;
      ASSERT_EQ(back.scans[i].range_min_m, real.scans[i].range_min_m) << i;
      ASSERT_EQ(back.scans[i].range_max_m, real.scans[i].range_max_m) << i;
    }
  }
}

// A LaserScan holds angle_min (-pi/2 here) as float32; rs-parse gives every recorded log's
// scans that geometry (CanonicalizeScanGeometry), so a bag and the log it came from agree
// exactly; without it the bag's angle_min is 4.4e-8 rad from the log's -pi/2.
TEST(Rosbag2, ScanGeometryIsTheCanonicalFloat32Geometry) {
  const std::string dir = TestDir();
  const Campaign c = SampleCampaign();
  WriteCampaignRosbag2(c, dir + "/run", "sqlite3", "");
  ParseOptions o;
  o.format = "rosbag";
  o.rosbag.ground_truth_topic = "/ground_truth";
  const Campaign back = LoadRosbagCampaign(dir + "/run", o);
  ASSERT_EQ(back.scans.size(), c.scans.size());
  LaserScan expected = c.scans[0];
  CanonicalizeScanGeometry(&expected);
  EXPECT_EQ(expected.angle_min_rad, static_cast<double>(static_cast<float>(-M_PI / 2)));
  EXPECT_NE(expected.angle_min_rad, -M_PI / 2);
  EXPECT_NEAR(expected.angle_min_rad, -M_PI / 2, 5e-8);
  EXPECT_EQ(expected.range_max_m, 30.0);  // Exact in float32: unchanged.
  EXPECT_EQ(expected.range_min_m, static_cast<double>(0.1f));
  for (const LaserScan& s : back.scans) {
    ASSERT_EQ(s.angle_min_rad, expected.angle_min_rad);
    ASSERT_EQ(s.angle_increment_rad, expected.angle_increment_rad);
    ASSERT_EQ(s.range_min_m, expected.range_min_m);
    ASSERT_EQ(s.range_max_m, expected.range_max_m);
  }
  LaserScan twice = expected;  // Canonical geometry stays as it is.
  CanonicalizeScanGeometry(&twice);
  EXPECT_EQ(twice.angle_min_rad, expected.angle_min_rad);
  EXPECT_EQ(twice.angle_increment_rad, expected.angle_increment_rad);
}

}  // namespace
}  // namespace rs
