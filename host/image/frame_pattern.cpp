// Stage 5, the image: one field, parsed once, so every frame's name is built the same way.
#include "image/frame_pattern.h"

#include "errors.h"

#include <cctype>

namespace phongcl {

FramePattern::FramePattern(const std::string& pattern, const std::string& option) : pattern_(pattern) {
    const std::string example = " (e.g. out_%04d.png: frame 7 is out_0007.png)";
    int fields = 0;
    for (std::size_t i = 0; i < pattern.size(); ++i) {
        std::string& text = fields == 0 ? before_ : after_;
        if (pattern[i] != '%') {
            text += pattern[i];
            continue;
        }
        const std::size_t start = i++;
        if (i < pattern.size() && pattern[i] == '%') {
            text += '%';
            continue;
        }
        bool zero = false;
        if (i < pattern.size() && pattern[i] == '0') zero = true, ++i;
        int width = 0;
        while (i < pattern.size() && std::isdigit(static_cast<unsigned char>(pattern[i])) && width < 100)
            width = width * 10 + (pattern[i++] - '0');
        if (i >= pattern.size() || pattern[i] != 'd' || width > 9)
            throw UsageError(option + " " + pattern + ": '" + pattern.substr(start, i + 1 - start) +
                             "' is not a frame number field; use one %d, %4d or %04d (width up to 9), and %% for a "
                             "literal %" + example);
        if (++fields > 1)
            throw UsageError(option + " " + pattern + ": more than one frame number field; a pattern has exactly one" +
                             example);
        zero_pad_ = zero;
        width_ = width;
    }
    if (fields == 0)
        throw UsageError(option + " " + pattern + ": --frames needs a pattern with one frame number field" + example);
}

std::string FramePattern::name(int frame) const {
    std::string number = std::to_string(frame);
    if (int(number.size()) < width_) number.insert(0, std::size_t(width_) - number.size(), zero_pad_ ? '0' : ' ');
    return before_ + number + after_;
}

}  // namespace phongcl
