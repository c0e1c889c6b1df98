#include "rmpc/codegen/expr.h"

#include <catch2/catch.hpp>

using rmpc::codegen::Expr;

TEST_CASE("smoke") {
  Expr x = Expr::symbol("x");
  CHECK((x + 0).is(x));
}
