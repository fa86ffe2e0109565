#pragma once
// The boundary search lives in study/ (study/boundary.hpp). This forward is kept only for
// apps/reproduce_cmd.cpp, which includes it by this name until its rewrite names study/: the one
// arrow up from ensemble/, listed under docs/design.md's Debts and allowed by name in the
// include-graph test. Include study/boundary.hpp instead.
#include "study/boundary.hpp"
