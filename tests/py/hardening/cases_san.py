"""Bad inputs of the C++ readers found by the libFuzzer targets (tests/fuzz/) and fixed, for the
docs table. tests/py/hardening/test_hardening_san.py builds each input and checks its message
through the Python bindings; the C++ regression tests are named in ``test``."""

CASES = [
    dict(id="map-node-data-100000-deep",
         input="a `.ot` or `.bt` map whose node data nests 100,000 levels (an OcTree has 16)",
         how="`OccupancyMap.load(path)`", exit=None,
         message="a node at depth 16 has children (an OcTree has 16 levels)",
         test="tests/py/hardening/test_hardening_san.py::test_case; ctest test_mapping "
              "MapFileFuzz.NodeDataDeeperThanTheTreeIsRefusedNotAStackOverflow"),
    dict(id="map-node-data-short",
         input="a `.ot` map whose node data ends before the node count of its header",
         how="`OccupancyMap.load(path)`", exit=None,
         message="truncated or corrupt: the node data ends after 8 of the 17 nodes the header announces",
         test="tests/py/hardening/test_hardening_san.py::test_case; ctest test_mapping "
              "MapFileFuzz.NodeCountsThatDisagreeWithTheHeaderAreRefused"),
    dict(id="map-node-data-more-than-header",
         input="a `.ot` map holding more nodes than its header announces",
         how="`OccupancyMap.load(path)`", exit=None,
         message="corrupt node data: more nodes than the 5 the header announces",
         test="tests/py/hardening/test_hardening_san.py::test_case; ctest test_mapping "
              "MapFileFuzz.NodeCountsThatDisagreeWithTheHeaderAreRefused"),
    dict(id="map-header-joined-line",
         input="a map header line `res 0.5 data` (OctoMap would start the node data elsewhere)",
         how="`OccupancyMap.load(path)`", exit=None,
         message="bad OctoMap header: expected 'res' and one valid value on a line of its own",
         test="tests/py/hardening/test_hardening_san.py::test_case; ctest test_mapping "
              "MapFileFuzz.HeaderLinesHoldOneKeyAndOneValue"),
    dict(id="json-object-of-300000-keys",
         input="a roadmap.json object of 300,000 keys (read in minutes before: nlohmann's ordered objects insert in linear time)",
         how="`Roadmap.from_json(text)`", exit=None,
         message="stats: an object with more than 256 keys (riskplan artifacts have a few dozen)",
         test="tests/py/hardening/test_hardening_san.py::test_case; ctest test_mapping "
              "RoadmapJson.AnObjectOfManyKeysIsRefusedAtTheLimit"),
    dict(id="json-100000-byte-key",
         input="a roadmap.json with a key of 100,000 bytes, twice",
         how="`Roadmap.from_json(text)`", exit=None,
         message="stats: the key '" + "k" * 56 + "...' appears twice",
         test="tests/py/hardening/test_hardening_san.py::test_case; ctest test_mapping "
              "RoadmapJson.LongKeysAreShortenedInMessages"),
]
