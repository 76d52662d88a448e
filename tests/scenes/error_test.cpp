// Unit tests of scenes/error.h: the message of an InputError, clipping, edit distance.
#include "scenes/error.h"

#include <gtest/gtest.h>

#include <string>

namespace scenes {
namespace {

TEST(InputErrorText, LongPartsAreClippedInTheMiddleAndKeptWholeInTheAccessors) {
  const std::string key(100000, 'q');
  const InputError e("shot.json", "/" + key, "unknown key '" + key + "'");
  EXPECT_LT(std::string(e.what()).size(), 1000u);
  EXPECT_NE(std::string(e.what()).find("(99761 bytes left out)"), std::string::npos) << e.what();
  EXPECT_EQ(e.where().size(), key.size() + 1);
  EXPECT_EQ(clip_for_message("short"), "short");
  // The edit distance does not run |a| x |b| steps for hostile names, and reports them as far apart.
  EXPECT_EQ(edit_distance(key, "camera"), key.size());
  EXPECT_EQ(edit_distance("camrea", "camera"), 2u);
}

TEST(EditDistance, CountsEditsAndSkipsHugeNames) {
  EXPECT_EQ(edit_distance("duration", "durtion"), 1u);
  EXPECT_EQ(edit_distance("", "abc"), 3u);
  EXPECT_EQ(edit_distance("kitten", "sitting"), 3u);
  const std::string huge(kMaxEditDistanceName + 1, 'x');
  EXPECT_EQ(edit_distance(huge, "x"), huge.size());  // not computed: as far as can be
}

}  // namespace
}  // namespace scenes
