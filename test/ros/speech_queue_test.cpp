// The behaviour nodes' unspoken utterances (include/stand_in_line/ros/speech_queue.h): spoken in
// order, and said again, in order, when text_to_speech comes back after going away with some.

#include "stand_in_line/ros/speech_queue.h"

#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace stand_in_line_ros {
namespace {

using Texts = std::vector<std::string>;

TEST(SpeechQueue, DoneInOrderEmptiesIt) {
  SpeechQueue q;
  EXPECT_TRUE(q.AllSpoken());
  q.Sent("hello");
  q.Sent("one coffee");
  EXPECT_FALSE(q.AllSpoken());
  q.Done("not sent");  // changes nothing
  EXPECT_EQ(q.Unspoken(), 2U);
  q.Done("one coffee");  // the later one: both are spoken (text_to_speech speaks in order)
  EXPECT_TRUE(q.AllSpoken());
}

TEST(SpeechQueue, WhatTheSpeakerTookAwayIsSaidAgainWhenItIsBack) {
  SpeechQueue q;
  bool lost = false;
  q.Sent("hello");
  q.Sent("one coffee");
  EXPECT_EQ(q.Step(true, &lost), Texts{});  // the speaker is there: nothing to do
  EXPECT_FALSE(lost);
  EXPECT_EQ(q.Step(false, &lost), Texts{});  // text_to_speech died
  EXPECT_TRUE(lost);
  EXPECT_EQ(q.Step(false, &lost), Texts{});
  EXPECT_FALSE(lost) << "warned once, not every cycle";
  EXPECT_EQ(q.Step(true, &lost), (Texts{"hello", "one coffee"}));  // respawned: both, in order
  EXPECT_EQ(q.Step(true, &lost), Texts{}) << "said again once";
  q.Done("one coffee");
  EXPECT_TRUE(q.AllSpoken());
}

TEST(SpeechQueue, AnUtteranceSentBeforeTheSpeakerWasUpIsSaidWhenItComes) {
  SpeechQueue q;
  bool lost = false;
  q.Sent("hello");
  EXPECT_EQ(q.Step(false, &lost), Texts{});
  EXPECT_EQ(q.Step(true, &lost), Texts{"hello"});
}

TEST(SpeechQueue, NothingUnspokenNothingToSayAgain) {
  SpeechQueue q;
  bool lost = false;
  EXPECT_EQ(q.Step(false, &lost), Texts{});
  EXPECT_FALSE(lost);
  q.Sent("hello");
  q.Done("hello");
  EXPECT_EQ(q.Step(false, &lost), Texts{});
  EXPECT_EQ(q.Step(true, &lost), Texts{});
}

}  // namespace
}  // namespace stand_in_line_ros
