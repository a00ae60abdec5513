// The paper's radar period, shared by the block tests.
#pragma once

namespace als::test {
inline constexpr double kDt = 0.05;  // s
}  // namespace als::test
