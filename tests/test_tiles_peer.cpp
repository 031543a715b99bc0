// SPDX-License-Identifier: GPL-3.0-or-later
// Tiles of the 5 peer files stitched against their untiled renders, 256 to
// 4096 px, with and without blur (docs/SCALE.md): every pixel within the
// tolerance (0.5/255). Labelled slow (the sanitizer pass skips it).
#include "test_tiles_util.h"

namespace {

using namespace dcurves;
using namespace dcurves::tiles_test;

class TilesOnPeerFiles : public ::testing::TestWithParam<const char*> {};

TEST_P(TilesOnPeerFiles, StitchIntoTheFullRender) {
  for (int w : {256, 512, 1024})
    for (bool blur : {false, true}) expect_seamless(GetParam(), w, blur, 3, 2);
}

TEST_P(TilesOnPeerFiles, StitchIntoTheFullRenderAt2048) {
  for (bool blur : {false, true}) expect_seamless(GetParam(), 2048, blur, 2, 2);
}

INSTANTIATE_TEST_SUITE_P(Peer, TilesOnPeerFiles,
                         ::testing::Values("fish.xml", "zephyr.xml", "lady_bug.xml", "poivron.xml", "face.xml"),
                         [](const auto& info) {
                           std::string s = info.param;
                           return s.substr(0, s.find('.'));
                         });


// At 4096 px the plan has half the output's resolution: the hardest file
// (face.xml, whose ring error decays slowest) without blur.
TEST(TilesPeer, StitchAtTwiceThePlanResolution) { expect_seamless("face.xml", 4096, false, 2, 2); }

}  // namespace
