// The pure router: routes are data, matched without a socket.
#include <gtest/gtest.h>

#include "http/router.hpp"

namespace mitralsph::server::http {
namespace {

Response echo(const Request& r) {
  nlohmann::json j = {{"path", r.path}};
  for (const auto& [k, v] : r.params) j["params"][k] = v;
  return Response::json(200, j);
}

Response mapError(std::exception_ptr e, const Request&) {
  try {
    std::rethrow_exception(e);
  } catch (const RouteNotFound&) {
    return Response::empty(404);
  } catch (const MethodNotAllowed& m) {
    Response r = Response::empty(405);
    r.headers.set("Allow", m.allow);
    return r;
  } catch (...) {
    return Response::empty(500);
  }
}

Router makeRouter() {
  return Router({{"GET", "/v1/jobs", Access::read, echo},
                 {"POST", "/v1/jobs", Access::submit, echo},
                 {"GET", "/v1/jobs/{id}", Access::read, echo},
                 {"GET", "/v1/jobs/{id}/result", Access::read, echo},
                 {"GET", "/v1/jobs/{id}/result.xmf", Access::read, echo},
                 {"GET", "/v1/jobs/{id}/snapshots/{frame}", Access::read, echo},
                 {"GET", "/boom", Access::read,
                  [](const Request&) -> Response { throw std::runtime_error("x"); }}},
                mapError);
}

Request get(const std::string& target, const std::string& method = "GET") {
  Request r;
  r.method = method;
  r.target = target;
  EXPECT_TRUE(parseTarget(target, r.path, r.query));
  return r;
}

TEST(Router, MatchesPathParameters) {
  const auto router = makeRouter();
  const auto res = router.handle(get("/v1/jobs/abc/snapshots/7"));
  ASSERT_EQ(res.status, 200u);
  const auto j = nlohmann::json::parse(res.body);
  EXPECT_EQ(j["params"]["id"], "abc");
  EXPECT_EQ(j["params"]["frame"], "7");
  EXPECT_EQ(res.route, "/v1/jobs/{id}/snapshots/{frame}");
}

TEST(Router, LiteralSegmentsDoNotCapture) {
  const auto router = makeRouter();
  EXPECT_EQ(router.handle(get("/v1/jobs/abc/result.xmf")).route, "/v1/jobs/{id}/result.xmf");
  EXPECT_EQ(router.handle(get("/v1/jobs/abc/result")).route, "/v1/jobs/{id}/result");
}

TEST(Router, UnknownPathIs404AndWrongMethodIs405WithAllow) {
  const auto router = makeRouter();
  EXPECT_EQ(router.handle(get("/v2/nothing")).status, 404u);
  EXPECT_EQ(router.handle(get("/v1/jobs/")).status, 404u);
  const auto res = router.handle(get("/v1/jobs", "DELETE"));
  EXPECT_EQ(res.status, 405u);
  EXPECT_EQ(res.headers.get("allow").value_or(""), "GET, POST");
}

TEST(Router, HeadIsAnsweredByGet) {
  const auto router = makeRouter();
  EXPECT_EQ(router.handle(get("/v1/jobs/x", "HEAD")).status, 200u);
}

TEST(Router, HandlerExceptionsGoThroughTheErrorMapper) {
  const auto router = makeRouter();
  EXPECT_EQ(router.handle(get("/boom")).status, 500u);
}

TEST(Router, MiddlewareWrapsMatchedRoutesWithTheirAccess) {
  auto router = makeRouter();
  router.use([](Request& r, const Route& route, const Next& next) {
    if (route.access == Access::submit) return Response::empty(401);
    r.tenant = "t1";
    return next(r);
  });
  EXPECT_EQ(router.handle(get("/v1/jobs", "POST")).status, 401u);
  EXPECT_EQ(router.handle(get("/v1/jobs")).status, 200u);
}

TEST(Target, DecodesQueryAndRefusesDotDot) {
  std::string path;
  std::map<std::string, std::string> q;
  ASSERT_TRUE(parseTarget("/v1/jobs?status=queued&tag=a%20b&x=1+2", path, q));
  EXPECT_EQ(path, "/v1/jobs");
  EXPECT_EQ(q["tag"], "a b");
  EXPECT_EQ(q["x"], "1 2");
  EXPECT_FALSE(parseTarget("/v1/../etc/passwd", path, q));
  EXPECT_FALSE(parseTarget("/v1/%2e%2e/x", path, q));
  EXPECT_FALSE(parseTarget("/v1/%zz", path, q));
  EXPECT_FALSE(parseTarget("http://host/v1", path, q));
  EXPECT_FALSE(parseTarget("/a%00b", path, q));
}

}  // namespace
}  // namespace mitralsph::server::http
