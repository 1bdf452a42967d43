// Stage 5, the image: the file names of a sequence's frames, from a printf-style pattern.
#pragma once

#include <string>

namespace phongcl {

// A pattern such as `out_%04d.png`: exactly one integer field, %d with an optional zero flag
// and width (%d, %4d, %04d), that the frame's number fills; %% writes a literal %.
class FramePattern {
public:
    // Throws UsageError naming `option` and the pattern when it has no integer field, more
    // than one, or a field other than %d (%s, %f, %x, ... would not make one name per frame).
    FramePattern(const std::string& pattern, const std::string& option);

    // The file name of frame `frame` (from 0).
    std::string name(int frame) const;
    const std::string& pattern() const { return pattern_; }

private:
    std::string pattern_;
    std::string before_, after_;  // the text around the field, %% already made %
    bool zero_pad_ = false;
    int width_ = 0;
};

}  // namespace phongcl
