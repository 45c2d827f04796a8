#pragma once

// The utterances a behaviour node has sent to text_to_speech and not yet heard back as spoken
// (speech/done carries each utterance's text, in order). When the speaker goes away with some of
// them unspoken (nobody subscribes to speech/say: text_to_speech died, or was not up yet when
// they were sent), they are to be sent again, in order, once it is back (respawned): a lost
// utterance must not leave the errand waiting for a speech/done that never comes. Plain C++ (the
// node does the publishing), so that it is tested without a master.

#include <algorithm>
#include <deque>
#include <string>
#include <vector>

namespace stand_in_line_ros {

class SpeechQueue {
 public:
  void Sent(const std::string& text) { unspoken_.push_back(text); }
  // speech/done for `text`: it and everything sent before it are spoken (text_to_speech speaks
  // in order); a text not waited for changes nothing.
  void Done(const std::string& text) {
    const auto it = std::find(unspoken_.begin(), unspoken_.end(), text);
    if (it != unspoken_.end()) unspoken_.erase(unspoken_.begin(), it + 1);
  }
  bool AllSpoken() const { return unspoken_.empty(); }
  size_t Unspoken() const { return unspoken_.size(); }

  // Once per cycle with whether anyone takes speech/say now. Returns what to send again: every
  // unspoken utterance when the speaker is back after being away with them, else nothing.
  // *lost says whether the speaker went away just now (for one warning).
  std::vector<std::string> Step(bool speaker_present, bool* lost) {
    *lost = false;
    if (unspoken_.empty()) {
      away_ = false;
      return {};
    }
    if (!speaker_present) {
      *lost = !away_;
      away_ = true;
      return {};
    }
    if (!away_) return {};
    away_ = false;
    return {unspoken_.begin(), unspoken_.end()};
  }

 private:
  std::deque<std::string> unspoken_;  // oldest first
  bool away_ = false;                 // the speaker went away with some unspoken
};

}  // namespace stand_in_line_ros
