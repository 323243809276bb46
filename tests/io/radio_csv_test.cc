#include "pipeline/io/radio_csv.h"

#include <gtest/gtest.h>

#include "pipeline/core/error.h"
#include "pipeline/io/parse.h"
#include "tests/io/test_util.h"

namespace rs {
namespace {

TEST(RadioCsv, WifiScansWithDevicesOffsetsAndQuotes) {
  const std::string dir = TestDir();
  WriteText(dir + "/wifi.csv",
            "timestamp,BSSID,SSID,level,frequency,capabilities,device\n"
            "1000,AA:BB:CC:DD:EE:01,\"cafe, free\",-50,2412,[ESS],phoneA\n"
            "1000,aa:bb:cc:dd:ee:02,x,-61,5180,[ESS],phoneA\n"
            "1000,aa:bb:cc:dd:ee:01,x,-70,2412,[ESS],phoneB\n"
            "# comment\n"
            "3500,aa:bb:cc:dd:ee:03,\"say \"\"hi\"\"\",-80,2437,[ESS],phoneA\n");
  RadioCsvOptions o;
  o.clock_offsets = {"phoneB=-0.5"};
  const std::vector<RadioScan> s = ReadWifiCsv(dir + "/wifi.csv", o);
  ASSERT_EQ(s.size(), 3u);
  EXPECT_DOUBLE_EQ(s[0].t_s, 1.0);
  EXPECT_EQ(s[0].device, "phoneA");
  ASSERT_EQ(s[0].readings.size(), 2u);
  EXPECT_EQ(s[0].readings[0].transmitter_id, "aa:bb:cc:dd:ee:01");
  EXPECT_DOUBLE_EQ(s[1].t_s, 0.5);  // phoneB's clock offset.
  EXPECT_DOUBLE_EQ(s[2].t_s, 3.5);

  o.time_unit = "s";
  const std::vector<RadioScan> merged = ReadRadioCsvFiles(dir, [&] {
    RadioCsvOptions m = o;
    m.wifi_files = {"wifi.csv"};
    return m;
  }());
  ASSERT_EQ(merged.size(), 3u);
  EXPECT_DOUBLE_EQ(merged[0].t_s, 999.5);  // Sorted by time.
}

TEST(RadioCsv, LteCellsAndDefaultDevice) {
  const std::string dir = TestDir();
  WriteText(dir + "/phone7.csv",
            "timestamp,ci,pci,earfcn,rsrp\n"
            "2000000,12345,17,1300,-101\n"
            "2000000,12346,18,1300,-110\n"
            "3000000,12345,17,1300,-99\n");
  RadioCsvOptions o;
  o.time_unit = "us";
  std::vector<RadioScan> s = ReadLteCsv(dir + "/phone7.csv", o);
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s[0].technology, Technology::kLte);
  EXPECT_EQ(s[0].device, "phone7");
  EXPECT_DOUBLE_EQ(s[1].t_s, 3.0);
  EXPECT_EQ(s[0].readings[1].transmitter_id, "lte:1300:18");
  o.lte_id = "ci";
  s = ReadLteCsv(dir + "/phone7.csv", o);
  EXPECT_EQ(s[0].readings[0].transmitter_id, "lte:ci:12345");
}

TEST(RadioCsv, MalformedRowsNameFileAndLine) {
  const std::string dir = TestDir();
  const std::string wifi_header = "timestamp,BSSID,SSID,level,frequency\n";
  const std::string lte_header = "timestamp,ci,pci,earfcn,rsrp\n";
  struct Case {
    bool wifi;
    std::string row;
    std::string what;
  };
  const std::vector<Case> cases = {
      {true, "1,aa:bb:cc:dd:ee,x,-50,2412", "column 'BSSID'"},
      {true, "1,aa:bb:cc:dd:ee:01,x,5,2412", "column 'level'"},
      {true, "1,aa:bb:cc:dd:ee:01,x,-50,0", "column 'frequency'"},
      {true, "t,aa:bb:cc:dd:ee:01,x,-50,2412", "column 'timestamp'"},
      {true, "1,aa:bb:cc:dd:ee:01,\"x,-50,2412", "unterminated quote"},
      {true, "1,aa:bb:cc:dd:ee:01,x,-50", "expected 5 fields"},
      {false, "1,5,504,1300,-100", "column 'pci'"},
      {false, "1,5,17,1300,-170", "column 'rsrp'"},
      {false, "1,x,17,1300,-100", "column 'ci'"},
  };
  for (size_t i = 0; i < cases.size(); ++i) {
    const std::string path = dir + "/bad" + std::to_string(i) + ".csv";
    WriteText(path, (cases[i].wifi ? wifi_header : lte_header) + cases[i].row + "\n");
    try {
      if (cases[i].wifi) {
        ReadWifiCsv(path, RadioCsvOptions());
      } else {
        ReadLteCsv(path, RadioCsvOptions());
      }
      ADD_FAILURE() << "accepted: " << cases[i].row;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(path + ":2: "), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(cases[i].what), std::string::npos) << e.what();
    }
  }
  WriteText(dir + "/nocol.csv", "timestamp,BSSID,SSID,level\n");
  EXPECT_THROW(ReadWifiCsv(dir + "/nocol.csv", RadioCsvOptions()), InputError);
  WriteText(dir + "/dup.csv", "timestamp,BSSID,SSID,level,frequency,level\n");
  EXPECT_THROW(ReadWifiCsv(dir + "/dup.csv", RadioCsvOptions()), InputError);
}

TEST(RadioCsv, OptionsAreChecked) {
  ParseOptions o;
  o.format = "carmen";
  o.radio_csv.clock_offsets = {"phoneA:0.5"};
  try {
    o.Check();
    ADD_FAILURE();
  } catch (const OptionError& e) {
    EXPECT_EQ(e.key(), "radio_csv.clock_offsets");
  }
  o.radio_csv.clock_offsets = {};
  o.radio_csv.time_unit = "min";
  EXPECT_THROW(o.Check(), OptionError);
  o.radio_csv.time_unit = "ms";
  o.format = "native";
  o.radio_csv.wifi_files = {"w.csv"};
  EXPECT_THROW(o.Check(), OptionError);
}

}  // namespace
}  // namespace rs
