// The XML file validates against proto-json/export-program.xsd (libxml2's XSD validator), and
// the schema is strict enough to reject what a broken writer would produce.
#include <gtest/gtest.h>

#include <libxml/parser.h>
#include <libxml/xmlschemas.h>

#include <cstdarg>
#include <cstdio>
#include <memory>
#include <string>

#include "export_fixture.hpp"

namespace seampath::programs {
namespace {

const std::string kXsd = std::string(SEAMPATH_SOURCE_DIR) + "/proto-json/export-program.xsd";

// Validation errors are collected instead of printed, so that a failure names them.
void collect(void* ctx, const char* fmt, ...) {
  char buf[1024];
  va_list args;
  va_start(args, fmt);
  std::vsnprintf(buf, sizeof buf, fmt, args);
  va_end(args);
  *static_cast<std::string*>(ctx) += buf;
}

// "" when `xml` is valid, else libxml2's messages.
std::string xsd_errors(const std::string& xml) {
  std::string errors;
  std::unique_ptr<xmlSchemaParserCtxt, decltype(&xmlSchemaFreeParserCtxt)> pctx(xmlSchemaNewParserCtxt(kXsd.c_str()),
                                                                                 xmlSchemaFreeParserCtxt);
  std::unique_ptr<xmlSchema, decltype(&xmlSchemaFree)> schema(xmlSchemaParse(pctx.get()), xmlSchemaFree);
  if (!schema) return "the XSD does not parse: " + kXsd;
  std::unique_ptr<xmlDoc, decltype(&xmlFreeDoc)> doc(
      xmlReadMemory(xml.data(), static_cast<int>(xml.size()), "program.xml", nullptr, XML_PARSE_NONET), xmlFreeDoc);
  if (!doc) return "not well-formed XML";
  std::unique_ptr<xmlSchemaValidCtxt, decltype(&xmlSchemaFreeValidCtxt)> vctx(xmlSchemaNewValidCtxt(schema.get()),
                                                                               xmlSchemaFreeValidCtxt);
  xmlSchemaSetValidErrors(vctx.get(), collect, collect, &errors);
  const int rc = xmlSchemaValidateDoc(vctx.get(), doc.get());
  return rc == 0 ? "" : errors.empty() ? "invalid" : errors;
}

std::string xml_of(const ExportRequest& r) {
  auto result = export_programs(r);
  EXPECT_TRUE(result);
  for (const ProgramFile& f : result->files)
    if (f.key == "xml") return f.text;
  return {};
}

TEST(ExportXml, ThreePointSeamValidates) {
  EXPECT_EQ(xsd_errors(xml_of(testing::three_point_request())), "");
}

TEST(ExportXml, OnePointWithoutArcAndDefaultsValidate) {
  ExportRequest r = testing::three_point_request();
  r.control_points.resize(1);
  r.settings.process.reset();
  r.settings.work_object = {};
  r.formats = {Format::xml};
  EXPECT_EQ(xsd_errors(xml_of(r)), "");
}

TEST(ExportXml, TheSchemaRejectsBrokenDocuments) {
  const std::string good = xml_of(testing::three_point_request());
  auto replaced = [&](const std::string& from, const std::string& to) {
    std::string s = good;
    s.replace(s.find(from), from.size(), to);
    return s;
  };
  EXPECT_NE(xsd_errors(replaced("target=\"pWeld2\"", "target=\"pWeld7\"")), "");  // a move to no target
  EXPECT_NE(xsd_errors(replaced("role=\"weld\"", "role=\"tack\"")), "");
  EXPECT_NE(xsd_errors(replaced("name=\"pWeld2\"", "name=\"pWeld1\"")), "");      // two targets, one name
  EXPECT_NE(xsd_errors(replaced("q1=\"0.27059805\"", "q1=\"1.5\"")), "");
  EXPECT_NE(xsd_errors(replaced("x=\"200.0000\"", "x=\"2e2\"")), "");
  EXPECT_NE(xsd_errors(replaced("<Speeds", "<Speed")), "");
}

}  // namespace
}  // namespace seampath::programs
