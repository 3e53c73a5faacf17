// Occupancy map files found by tests/fuzz/map_fuzz.cpp: node data that OctoMap's recursive
// readers would follow deeper than the tree's 16 levels (a stack overflow at about 10,000
// levels), node data shorter or longer than the header says, and headers whose node data would
// start elsewhere for OctoMap than for riskplan. Each is refused with MapFileError naming the file.

#include <gtest/gtest.h>

#include <string>

#include "helpers.hpp"
#include "riskplan/mapping/errors.hpp"
#include "riskplan/mapping/occupancy_map.hpp"

namespace riskplan::mapping {
namespace {

using testing::TempDir;
using testing::write_text;

std::string header(bool binary, std::size_t size, const std::string& res = "0.5") {
  return std::string(binary ? "# Octomap OcTree binary file\n" : "# Octomap OcTree file\n") + "id OcTree\nsize " +
         std::to_string(size) + "\nres " + res + "\ndata\n";
}

/// `levels` nodes, each the first child of the one before, the last a leaf: in `.ot`, a float
/// log-odds and the child byte per node; in `.bt`, the child codes (11: a child with children,
/// 10: a free leaf) of each node.
std::string chain(bool binary, std::size_t levels) {
  std::string data;
  for (std::size_t i = 0; i + 1 < levels; ++i) data += binary ? std::string("\x03\x00", 2) : std::string("\0\0\0\0\x01", 5);
  data += binary ? std::string("\x01\x00", 2) : std::string(5, '\0');
  return data;
}

std::string load_error(const std::string& path) {
  try {
    OccupancyMap::load(path);
  } catch (const MapFileError& e) {
    EXPECT_EQ(e.path(), path);
    return e.what();
  }
  ADD_FAILURE() << path << " was read";
  return "";
}

TEST(MapFileFuzz, NodeDataDeeperThanTheTreeIsRefusedNotAStackOverflow) {
  TempDir dir;
  for (const bool binary : {true, false}) {
    const std::string path = dir.file(binary ? "deep.bt" : "deep.ot");
    // 100,000 levels: OctoMap's reader would recurse once per level.
    write_text(path, header(binary, 100000) + chain(binary, 100000));
    EXPECT_NE(load_error(path).find("a node at depth 16 has children (an OcTree has 16 levels)"), std::string::npos) << path;
  }
}

TEST(MapFileFuzz, AChainOfSixteenLevelsIsAValidMap) {
  // The deepest chain an OcTree holds: root, 15 inner nodes, a leaf at depth 16 (.ot), or the
  // root and 15 inner nodes whose last has a free leaf child (.bt), one full-resolution voxel.
  TempDir dir;
  write_text(dir.file("chain.ot"), header(false, 17) + chain(false, 17));
  const OccupancyMap ot = OccupancyMap::load(dir.file("chain.ot"));
  EXPECT_EQ(ot.num_occupied() + ot.num_free(), 1u);
  write_text(dir.file("chain.bt"), header(true, 17) + chain(true, 16));
  const OccupancyMap bt = OccupancyMap::load(dir.file("chain.bt"));
  EXPECT_EQ(bt.num_free(), 1u);
  EXPECT_EQ(bt.num_occupied(), 0u);
  // One level more is refused.
  write_text(dir.file("over.ot"), header(false, 18) + chain(false, 18));
  EXPECT_NE(load_error(dir.file("over.ot")).find("a node at depth 16 has children"), std::string::npos);
  write_text(dir.file("over.bt"), header(true, 18) + chain(true, 17));
  EXPECT_NE(load_error(dir.file("over.bt")).find("a node at depth 16 has children"), std::string::npos);
}

TEST(MapFileFuzz, NodeCountsThatDisagreeWithTheHeaderAreRefused) {
  TempDir dir;
  write_text(dir.file("short.ot"), header(false, 17) + chain(false, 17).substr(0, 40));
  EXPECT_NE(load_error(dir.file("short.ot")).find("truncated or corrupt: the node data ends after 8 of the 17 nodes"),
            std::string::npos);
  write_text(dir.file("few.bt"), header(true, 20) + chain(true, 16));
  EXPECT_NE(load_error(dir.file("few.bt")).find("the header announces 20 nodes, the data holds 17"), std::string::npos);
  write_text(dir.file("many.ot"), header(false, 5) + chain(false, 17));
  EXPECT_NE(load_error(dir.file("many.ot")).find("more nodes than the 5 the header announces"), std::string::npos);
}

TEST(MapFileFuzz, HeaderLinesHoldOneKeyAndOneValue) {
  // OctoMap reads "res 0.5 data" as the res and the start of the data; riskplan would have
  // checked other bytes than OctoMap then reads.
  TempDir dir;
  write_text(dir.file("joined.ot"), "# Octomap OcTree file\nid OcTree\nsize 1\nres 0.5 data\n" + chain(false, 1) + "\n");
  EXPECT_NE(load_error(dir.file("joined.ot")).find("expected 'res' and one valid value on a line of its own, got 'res 0.5 data'"),
            std::string::npos);
  // Not a number for the stream reader, or out of the double range.
  for (const char* res : {"inf", "nan", "1e999", "half"}) {
    write_text(dir.file("res.bt"), header(true, 1, res) + chain(true, 1));
    EXPECT_NE(load_error(dir.file("res.bt")).find("bad OctoMap header: expected 'res' and one valid value"), std::string::npos) << res;
  }
  for (const char* res : {"0", "-1", "-0"}) {
    write_text(dir.file("res.bt"), header(true, 1, res) + chain(true, 1));
    EXPECT_NE(load_error(dir.file("res.bt")).find("a positive 'res' before 'data'"), std::string::npos) << res;
  }
}

}  // namespace
}  // namespace riskplan::mapping
