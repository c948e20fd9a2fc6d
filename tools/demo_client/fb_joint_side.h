// Which side of the body an XR_FB_body_tracking joint (+ XR_META_body_tracking_full_body's lower
// body) is on, by its index alone: the sheet colours a bone by the joint it ends at. (Deciding by
// where the joint is, e.g. left of the root, turns a user who faces +Z all grey on the left.)
#pragma once
#include <cstdint>

#include "sheet_svg.h"

namespace demo {

inline intentbody::sheet::Side fb_joint_side(uint32_t j) {
    // FB: 8-12 left shoulder..wrist, 13-17 right, 18-43 left hand, 44-69 right hand;
    // META full body: 70-76 left leg and foot, 77-83 right.
    if ((j >= 8 && j <= 12) || (j >= 18 && j <= 43) || (j >= 70 && j <= 76)) return intentbody::sheet::Side::kLeft;
    if ((j >= 13 && j <= 17) || (j >= 44 && j <= 69) || (j >= 77 && j <= 83)) return intentbody::sheet::Side::kRight;
    return intentbody::sheet::Side::kCentre;
}

// Finger joints (drawn thin).
inline bool fb_joint_is_finger(uint32_t j) { return j >= 18 && j <= 69; }

}  // namespace demo
