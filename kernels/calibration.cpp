#include "kernels/calibration.h"

#include <tinyxml2.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <iterator>
#include <numbers>
#include <regex>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string_view>

#include "kernels/errors.h"
#include "kernels/image_io.h"
#include "kernels/lattice.h"
#include "kernels/yaml_file.h"

namespace plensim {
namespace {

using tinyxml2::XMLElement;

// The quantity an element holds, by the units the RayCalibData format writes for it.
enum class Quantity { pixels, angle, lens_units, virtual_depth };

// Spellings of the units attribute, by what they measure. A units attribute that names another
// quantity's unit, or a physical length (metric or inches), is an error; degrees and milliradians are converted to radians; a
// spelling not listed here is read as the format's unit (other RayCalibData readers ignore it).
struct UnitSpelling {
    std::string_view spelling;
    std::string_view measures;   // "pix", "rad", "deg", "mrad", "lens", "virtual_depth", "physical length"
};
constexpr UnitSpelling kUnitSpellings[] = {
    {"pix", "pix"},      {"px", "pix"},          {"pixel", "pix"},         {"pixels", "pix"},
    {"rad", "rad"},      {"radian", "rad"},      {"radians", "rad"},       {"deg", "deg"},
    {"degree", "deg"},   {"degrees", "deg"},     {"mrad", "mrad"},         {"milliradian", "mrad"},
    {"milliradians", "mrad"},                    {"lens", "lens"},         {"lenses", "lens"},
    {"virtual_depth", "virtual_depth"},          {"m", "physical length"},   {"cm", "physical length"},
    {"mm", "physical length"}, {"um", "physical length"}, {"\u00b5m", "physical length"},
    {"\u03bcm", "physical length"}, {"micron", "physical length"}, {"nm", "physical length"},
    // Lengths spelled out: without them a diameter in "millimetre" would be read as pixels.
    {"microns", "physical length"},     {"micrometer", "physical length"},  {"micrometers", "physical length"},
    {"micrometre", "physical length"},  {"micrometres", "physical length"}, {"millimeter", "physical length"},
    {"millimeters", "physical length"}, {"millimetre", "physical length"},  {"millimetres", "physical length"},
    {"centimeter", "physical length"},  {"centimeters", "physical length"}, {"centimetre", "physical length"},
    {"centimetres", "physical length"}, {"meter", "physical length"},       {"meters", "physical length"},
    {"metre", "physical length"},       {"metres", "physical length"},      {"nanometer", "physical length"},
    {"nanometers", "physical length"},  {"nanometre", "physical length"},   {"nanometres", "physical length"},
    {"in", "physical length"},          {"inch", "physical length"},        {"inches", "physical length"},
};

std::string_view format_unit(Quantity q) {
    switch (q) {
        case Quantity::pixels: return "pix";
        case Quantity::angle: return "rad";
        case Quantity::lens_units: return "lens";
        case Quantity::virtual_depth: return "virtual_depth";
    }
    return "";
}

struct XmlReader {
    const std::string& name;

    [[noreturn]] void fail(const XMLElement* at, const std::string& message) const {
        throw InputError(located(name, at ? at->GetLineNum() : 0, message));
    }

    const XMLElement* child(const XMLElement* parent, const char* tag, const std::string& path) const {
        const XMLElement* e = parent->FirstChildElement(tag);
        if (!e) fail(parent, "missing element <" + path + ">");
        // Which of two values the camera meant cannot be told, so a repeated element is an error.
        if (const XMLElement* again = e->NextSiblingElement(tag))
            fail(again, "element <" + path + "> appears twice (first at line " + std::to_string(e->GetLineNum()) + ")");
        return e;
    }

    // The factor that turns the element's value into the format's unit for `q` (1 without a units
    // attribute); an error when the attribute names a unit of something else.
    double unit_scale(const XMLElement* e, const std::string& path, Quantity q) const {
        const char* attribute = e->Attribute("units");
        if (attribute == nullptr || *attribute == '\0') return 1.0;
        // Spellings differ in case and white space between writers ("DEG", " deg"): compare without them.
        std::string units(attribute);
        units.erase(0, units.find_first_not_of(" \t\r\n"));
        units.erase(units.find_last_not_of(" \t\r\n") + 1);
        std::transform(units.begin(), units.end(), units.begin(),
                       [](unsigned char c) { return static_cast<char>(c < 0x80 ? std::tolower(c) : c); });
        for (const UnitSpelling& u : kUnitSpellings) {
            if (u.spelling != units) continue;
            if (u.measures == format_unit(q)) return 1.0;
            if (q == Quantity::angle && u.measures == "deg") return std::numbers::pi / 180.0;
            if (q == Quantity::angle && u.measures == "mrad") return 1e-3;
            fail(e, "element <" + path + "> has units '" + std::string(attribute) + "'; plensim needs it in " +
                        std::string(format_unit(q)));
        }
        return 1.0;
    }

    double number(const XMLElement* parent, const char* tag, const std::string& path, Quantity q) const {
        return number(parent, tag, path) * unit_scale(child(parent, tag, path), path, q);
    }

    double number(const XMLElement* parent, const char* tag, const std::string& path) const {
        const XMLElement* e = child(parent, tag, path);
        // GetText() is the first text node only: "17<!-- c -->.3" would read as 17. A comment
        // beside the number is no part of it; two pieces of text around one are no number.
        const char* text = nullptr;
        for (const tinyxml2::XMLNode* n = e->FirstChild(); n; n = n->NextSibling()) {
            if (n->ToComment()) continue;
            if (n->ToElement()) fail(e, "element <" + path + "> must hold only its number (it holds an element <" + std::string(n->Value()) + ">)");
            if (!n->ToText()) fail(e, "element <" + path + "> must hold only its number (it holds markup that is not text)");
            if (std::string_view(n->Value()).find_first_not_of(" \t\r\n") == std::string_view::npos) continue;
            if (text) fail(e, "element <" + path + "> must hold only its number (it is split in two by a comment or a CDATA section)");
            text = n->Value();
        }
        // The whole text must be the number (surrounding white space aside): sscanf, which
        // tinyxml2's QueryDoubleText uses, would read "1,7" as 1 and "2.5 px" as 2.5, and it
        // follows the C locale's decimal point. from_chars does neither.
        const std::string_view all = text ? std::string_view(text) : std::string_view();
        const auto first = all.find_first_not_of(" \t\r\n");
        const auto last = all.find_last_not_of(" \t\r\n");
        const std::string_view digits = first == std::string_view::npos ? std::string_view() : all.substr(first, last - first + 1);
        double value = 0.0;
        const char* begin = digits.data();
        const char* end = begin + digits.size();
        // from_chars takes no leading '+'; after one, a second sign ("+-13.1") is no number.
        const bool plus = !digits.empty() && *begin == '+';
        if (plus) ++begin;
        const auto [stop, error] = std::from_chars(begin, end, value);
        if (digits.empty() || (plus && begin != end && *begin == '-') || error != std::errc() || stop != end)
            fail(e, "element <" + path + "> is not a number: '" + std::string(text ? text : "") + "'");
        if (!std::isfinite(value)) fail(e, "element <" + path + "> is not finite");
        return value;
    }

    // A pair <tag units="..."><x/><y/></tag>; the units attribute is on the pair.
    Vec2 vec(const XMLElement* parent, const char* tag, const std::string& path, Quantity q) const {
        const XMLElement* e = child(parent, tag, path);
        const double scale = unit_scale(e, path, q);
        return {number(e, "x", path + "/x") * scale, number(e, "y", path + "/y") * scale};
    }
};

// Latin-1 byte b is U+00b. windows-1252's 0x80..0x9F (curly quotes, dashes) are taken as the
// Latin-1 controls: they can only matter in comments, as no value or unit spells with them.
std::string latin1_to_utf8(const std::string& text) {
    std::string utf8;
    utf8.reserve(text.size() + text.size() / 8);
    for (const char ch : text) {
        const auto b = static_cast<unsigned char>(ch);
        if (b < 0x80) {
            utf8 += ch;
        } else {
            utf8 += static_cast<char>(0xC0 | (b >> 6));
            utf8 += static_cast<char>(0x80 | (b & 0x3F));
        }
    }
    return utf8;
}

// The offset of the first byte that does not belong to a well-formed UTF-8 sequence (RFC 3629:
// no overlong forms, no surrogates, nothing above U+10FFFF), or npos when the text is UTF-8.
std::size_t first_invalid_utf8(const std::string& text) {
    std::size_t i = 0;
    while (i < text.size()) {
        const auto b = static_cast<unsigned char>(text[i]);
        std::size_t length = 0;
        unsigned char low = 0x80, high = 0xBF;   // the range of the second byte
        if (b < 0x80) length = 1;
        else if (b >= 0xC2 && b <= 0xDF) length = 2;
        else if (b >= 0xE0 && b <= 0xEF) { length = 3; if (b == 0xE0) low = 0xA0; if (b == 0xED) high = 0x9F; }
        else if (b >= 0xF0 && b <= 0xF4) { length = 4; if (b == 0xF0) low = 0x90; if (b == 0xF4) high = 0x8F; }
        else return i;
        if (i + length > text.size()) return i;
        for (std::size_t k = 1; k < length; ++k) {
            const auto c = static_cast<unsigned char>(text[i + k]);
            if (c < (k == 1 ? low : 0x80) || c > (k == 1 ? high : 0xBF)) return i;
        }
        i += length;
    }
    return std::string::npos;
}

// The file's text in UTF-8, the only encoding tinyxml2 reads (it ignores the declaration, so a
// Latin-1 "µm" would not match its spelling and the length would be taken as pixels). A Latin-1 or
// windows-1252 file is converted, and so is a file without an encoding declaration whose bytes are
// not UTF-8 (it cannot be UTF-8, and a Windows tool's "ANSI" text is the common case). A file that
// declares UTF-8 but is not, UTF-16 and other declared encodings are refused.
std::string as_utf8(const std::string& text, const std::string& name) {
    const auto starts = [&](std::size_t at, std::string_view prefix) { return text.compare(at, prefix.size(), prefix) == 0; };
    // With a byte-order mark, or without one: '<' is the first character and has a zero byte beside it.
    using namespace std::string_view_literals;
    if (starts(0, "\xFF\xFE"sv) || starts(0, "\xFE\xFF"sv) || starts(0, "<\0"sv) || starts(0, "\0<"sv))
        throw InputError(located(name, 0, "is UTF-16; save it as UTF-8"));
    const bool utf8_mark = starts(0, "\xEF\xBB\xBF"sv);
    const std::size_t start = utf8_mark ? 3 : 0;
    std::string encoding;   // lower case; empty without a declaration naming one
    std::string declared;   // as written
    if (starts(start, "<?xml"sv)) {
        const std::string declaration = text.substr(start, text.find("?>", start) - start);
        static const std::regex encoding_attribute(R"(\sencoding\s*=\s*["']([^"']*)["'])");
        std::smatch match;
        if (std::regex_search(declaration, match, encoding_attribute)) {
            declared = match[1].str();
            encoding = declared;
            std::transform(encoding.begin(), encoding.end(), encoding.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
        }
    }
    constexpr std::string_view latin1[] = {"iso-8859-1", "iso8859-1", "iso_8859-1", "latin1", "latin-1", "l1", "windows-1252", "cp1252"};
    if (std::find(std::begin(latin1), std::end(latin1), encoding) != std::end(latin1)) {
        if (utf8_mark)   // which of the two is wrong cannot be told
            throw InputError(located(name, 1, "starts with the UTF-8 byte-order mark but declares encoding '" + declared +
                                                  "'; save it as UTF-8 with a matching declaration"));
        return latin1_to_utf8(text);
    }
    const bool declared_utf8 = encoding == "utf-8" || encoding == "utf8" || encoding == "us-ascii" || encoding == "ascii";
    if (!encoding.empty() && !declared_utf8)
        throw InputError(located(name, 1, "the XML declaration names encoding '" + declared +
                                              "'; plensim reads UTF-8, ISO-8859-1 or windows-1252: save it as UTF-8"));
    const std::size_t bad = first_invalid_utf8(text);
    if (bad == std::string::npos) return text;
    if (declared_utf8 || utf8_mark) {
        const int line = static_cast<int>(std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(bad), '\n')) + 1;
        char byte[8];
        std::snprintf(byte, sizeof byte, "0x%02X", static_cast<unsigned>(static_cast<unsigned char>(text[bad])));
        throw InputError(located(name, line, std::string("is marked UTF-8 but byte ") + byte +
                                                 " is not UTF-8; declare its real encoding or save it as UTF-8"));
    }
    return latin1_to_utf8(text);
}

// tinyxml2's error as a reader's words: what is wrong, and the element it was reading (tinyxml2's
// own text is "Error=XML_ERROR_... ErrorID=14 (0xe) Line number=2: XMLElement name=offset").
std::string xml_error_text(const tinyxml2::XMLDocument& doc) {
    std::string what;
    switch (doc.ErrorID()) {
        case tinyxml2::XML_ERROR_EMPTY_DOCUMENT: return "malformed XML: the file holds no element";
        case tinyxml2::XML_ERROR_MISMATCHED_ELEMENT: what = "an end tag that does not match its start tag"; break;
        case tinyxml2::XML_ERROR_PARSING_ELEMENT: what = "an element that does not parse (cut short, or a stray '<')"; break;
        case tinyxml2::XML_ERROR_PARSING_ATTRIBUTE: what = "an attribute that does not parse (cut short, or a missing quote)"; break;
        case tinyxml2::XML_ERROR_PARSING_TEXT: what = "text that does not parse"; break;
        case tinyxml2::XML_ERROR_PARSING_CDATA: what = "a CDATA section that does not parse"; break;
        case tinyxml2::XML_ERROR_PARSING_COMMENT: what = "a comment that does not parse"; break;
        case tinyxml2::XML_ERROR_PARSING_DECLARATION: what = "a declaration that does not parse"; break;
        case tinyxml2::XML_ELEMENT_DEPTH_EXCEEDED: what = "elements nested too deep"; break;
        default: what = "the document does not parse"; break;
    }
    const std::string raw = doc.ErrorStr() ? doc.ErrorStr() : "";
    const std::size_t name = raw.find("name=");
    if (name != std::string::npos) what += " (in <" + raw.substr(name + 5) + ">)";
    return "malformed XML: " + what;
}

}  // namespace

Calibration parse_calibration_xml_text(const std::string& file_text, const std::string& name) {
    const std::string text = as_utf8(file_text, name);
    tinyxml2::XMLDocument doc;
    if (doc.Parse(text.c_str(), text.size()) != tinyxml2::XML_SUCCESS)
        throw InputError(located(name, doc.ErrorLineNum(), xml_error_text(doc)));
    const XMLElement* root = doc.RootElement();
    if (!root || std::string(root->Name()) != "RayCalibData")
        throw InputError(located(name, root ? root->GetLineNum() : 0, "root element is not <RayCalibData>"));
    // tinyxml2 reads past the root: a second one (two files run together) would be ignored.
    if (const XMLElement* second = root->NextSiblingElement())
        throw InputError(located(name, second->GetLineNum(), "a second root element <" + std::string(second->Name()) +
                                                                 "> after <RayCalibData> (a calibration file holds one)"));
    XmlReader r{name};
    Calibration c;
    c.offset_px = r.vec(root, "offset", "offset", Quantity::pixels);
    c.diameter_px = r.number(root, "diameter", "diameter", Quantity::pixels);
    c.rotation_rad = r.number(root, "rotation", "rotation", Quantity::angle);
    // Any angle is a lattice orientation, but far beyond a turn sin and cos lose the precision
    // the lens centres need (and such a value is a typo).
    if (std::abs(c.rotation_rad) > 100.0)
        r.fail(root->FirstChildElement("rotation"), "element <rotation> is " + message_number(c.rotation_rad) +
                                                        " rad; expected an angle within +-100 rad");
    c.lens_border_px = r.number(root, "lens_border", "lens_border", Quantity::pixels);
    if (root->FirstChildElement("tcp")) {
        c.tcp_virtual_depth = r.number(root, "tcp", "tcp", Quantity::virtual_depth);
        // A virtual depth is a distance ratio, never negative (0 stands for "not known": what
        // calibrations without one write back).
        if (c.tcp_virtual_depth < 0.0) r.fail(root->FirstChildElement("tcp"), "element <tcp> must be a virtual depth >= 0");
    }
    c.lens_base_x = r.vec(root, "lens_base_x", "lens_base_x", Quantity::lens_units);
    c.lens_base_y = r.vec(root, "lens_base_y", "lens_base_y", Quantity::lens_units);
    c.source.file = name;
    c.source.lens_base_x_line = root->FirstChildElement("lens_base_x")->GetLineNum();
    c.source.lens_base_y_line = root->FirstChildElement("lens_base_y")->GetLineNum();
    c.source.diameter_line = root->FirstChildElement("diameter")->GetLineNum();
    c.source.offset_line = root->FirstChildElement("offset")->GetLineNum();
    c.source.lens_border_line = root->FirstChildElement("lens_border")->GetLineNum();
    if (root->FirstChildElement("sub_grid_base")) c.sub_grid_base = r.vec(root, "sub_grid_base", "sub_grid_base", Quantity::lens_units);

    if (c.diameter_px < 2.0) r.fail(root->FirstChildElement("diameter"), "diameter must be >= 2 px, got " + message_number(c.diameter_px));
    if (c.lens_border_px < 0.0 || c.lens_border_px >= c.diameter_px / 2.0)
        r.fail(root->FirstChildElement("lens_border"), "lens_border must lie in [0, diameter/2)");

    bool seen[3] = {false, false, false};
    for (const XMLElement* t = root->FirstChildElement("lens_type"); t; t = t->NextSiblingElement("lens_type")) {
        // Exactly one digit 0..2 (sscanf would take "1x" or "1.5" for 1); surrounding spaces are
        // not part of the value (XML writers pad attributes, as they pad element text).
        const char* id_text = t->Attribute("id");
        std::string_view id_view = id_text ? std::string_view(id_text) : std::string_view();
        const auto first = id_view.find_first_not_of(" \t\r\n");
        id_view = first == std::string_view::npos ? std::string_view() : id_view.substr(first, id_view.find_last_not_of(" \t\r\n") - first + 1);
        if (id_view.size() != 1 || id_view[0] < '0' || id_view[0] > '2')
            r.fail(t, "lens_type needs an attribute id in 0..2, got '" + std::string(id_view) + "'");
        const int id = id_view[0] - '0';
        if (seen[id]) r.fail(t, "lens_type id=" + std::to_string(id) + " appears twice");
        seen[id] = true;
        const std::string path = "lens_type id=" + std::to_string(id);
        LensTypeCalibration& lt = c.lens_types[static_cast<std::size_t>(id)];
        c.source.lens_type_line[static_cast<std::size_t>(id)] = t->GetLineNum();
        lt.offset = r.vec(t, "offset", path + "/offset", Quantity::lens_units);
        const XMLElement* range = r.child(t, "depth_range", path + "/depth_range");
        r.unit_scale(range, path + "/depth_range", Quantity::virtual_depth);   // the range's units: a check only
        lt.depth_min = r.number(range, "min", path + "/depth_range/min");
        lt.depth_max = r.number(range, "max", path + "/depth_range/max");
        // A virtual depth is a distance ratio, never negative; a range from 0 ("anything nearer
        // than max") is kept, as 0 is for <tcp>, so that a camera file writing it is still read.
        if (!(lt.depth_min >= 0.0))
            r.fail(range->FirstChildElement("min"), "element <" + path + "/depth_range/min> must be a virtual depth >= 0");
        if (!(lt.depth_min < lt.depth_max)) r.fail(range, path + ": depth_range min must be below max");
    }
    for (int id = 0; id < 3; ++id)
        if (!seen[id]) r.fail(root, "missing <lens_type id=\"" + std::to_string(id) + "\">");
    return c;
}

Calibration read_calibration_xml(const std::string& path) {
    return parse_calibration_xml_text(read_text_input(path, "calibration file"), path);
}

std::string calibration_to_xml_text(const Calibration& c, CalibrationDigits digits) {
    auto num = [digits](double v) {
        char buf[64];
        if (digits == CalibrationDigits::exact) return std::string(buf, std::to_chars(buf, buf + sizeof buf, v).ptr);
        std::snprintf(buf, sizeof buf, "%.12f", v);
        return std::string(buf);
    };
    auto vec = [&](const char* tag, const char* units, Vec2 v, const char* indent) {
        return std::string(indent) + "<" + tag + " units=\"" + units + "\">\n" + indent + "  <x>" + num(v.x) + "</x>\n" +
               indent + "  <y>" + num(v.y) + "</y>\n" + indent + "</" + tag + ">\n";
    };
    std::string s = "<RayCalibData version=\"1.0\">\n";
    s += vec("offset", "pix", c.offset_px, "  ");
    s += "  <diameter units=\"pix\">" + num(c.diameter_px) + "</diameter>\n";
    s += "  <rotation units=\"rad\">" + num(c.rotation_rad) + "</rotation>\n";
    s += "  <lens_border units=\"pix\">" + num(c.lens_border_px) + "</lens_border>\n";
    s += "  <tcp units=\"virtual_depth\">" + num(c.tcp_virtual_depth) + "</tcp>\n";
    s += vec("lens_base_x", "lens", c.lens_base_x, "  ");
    s += vec("lens_base_y", "lens", c.lens_base_y, "  ");
    s += vec("sub_grid_base", "lens", c.sub_grid_base, "  ");
    for (int id = 0; id < 3; ++id) {
        const LensTypeCalibration& lt = c.lens_types[static_cast<std::size_t>(id)];
        s += "  <lens_type id=\"" + std::to_string(id) + "\">\n";
        s += vec("offset", "lens", lt.offset, "    ");
        s += "    <depth_range units=\"virtual_depth\">\n      <min>" + num(lt.depth_min) + "</min>\n      <max>" +
             num(lt.depth_max) + "</max>\n    </depth_range>\n  </lens_type>\n";
    }
    s += "</RayCalibData>\n";
    return s;
}

void write_calibration_xml(const std::string& path, const Calibration& calibration) {
    write_text_file_atomic(path, calibration_to_xml_text(calibration));
}

CameraConstants read_camera_constants_yaml(const std::string& path) {
    const YAML::Node root = load_yaml_file(path, "camera constants file");
    if (!root.IsMap()) throw InputError(located(path, root.Mark().line + 1, "expected a mapping"));
    CameraConstants cc;
    const std::pair<const char*, double*> keys[] = {{"focal_length_mm", &cc.focal_length_mm},
                                                   {"mla_to_main_lens_mm", &cc.mla_to_main_lens_mm},
                                                   {"mla_to_sensor_mm", &cc.mla_to_sensor_mm}};
    for (const auto& kv : root) {
        if (!kv.first.IsScalar()) throw InputError(located(path, kv.first.Mark().line + 1, "keys must be plain names"));
        const std::string key = kv.first.Scalar();
        bool known = false;
        for (const auto& [name, target] : keys) {
            if (key != name) continue;
            known = true;
            // An empty value's null node is marked at the next token, often the next line: the key's line.
            if (kv.second.IsNull()) throw InputError(located(path, kv.first.Mark().line + 1, "key '" + key + "': expected a number"));
            try {
                *target = kv.second.as<double>();
            } catch (const YAML::Exception&) {
                throw InputError(located(path, kv.second.Mark().line + 1, "key '" + key + "': expected a number"));
            }
            // Eq. 9 multiplies and divides by these lengths: .inf, or 1e308 mm, overflows into object
            // distances of nothing, and 1e-300 mm underflows into distances of 0 mm. A micrometre
            // and a kilometre bound any camera.
            constexpr double kMinLengthMm = 1e-3, kMaxLengthMm = 1e6;
            if (!(*target >= kMinLengthMm) || !(*target <= kMaxLengthMm))
                throw InputError(located(path, kv.second.Mark().line + 1, "key '" + key + "': expected a length in mm from 0.001 to 1e6, got '" +
                                                                              kv.second.Scalar() + "'"));
        }
        if (!known) {
            std::vector<const char*> names;
            for (const auto& [name, target] : keys) names.push_back(name);
            const std::string accepted = joined(names);
            throw InputError(located(path, kv.first.Mark().line + 1, "unknown key '" + key + "' (a camera file holds " + accepted + ")"));
        }
    }
    // A missing key has no line of its own: the mapping's first line is where it belongs.
    for (const auto& [name, target] : keys)
        if (*target <= 0.0) throw InputError(located(path, root.Mark().line + 1, std::string("missing key '") + name + "'"));
    return cc;
}

namespace {

// Eq. 12: the radius r_L - b_mu around a lens centre within which pixels belong to its micro-image.
double usable_radius_px(const Calibration& c) { return c.diameter_px / 2.0 - c.lens_border_px; }

// "lens_border B px leaves micro-images of radius r_L - b_mu = R px (Eq. 12), which <consequence>".
std::string small_micro_images(const Calibration& c, const std::string& consequence) {
    return "lens_border " + message_number(c.lens_border_px) + " px leaves micro-images of radius r_L - b_mu = " +
           message_number(usable_radius_px(c)) + " px (Eq. 12), which " + consequence;
}

}  // namespace

CalibrationMisfit calibration_misfit(const Calibration& c, int width, int height) {
    const auto number = message_number;
    const std::string image = std::to_string(width) + "x" + std::to_string(height) + " image";
    if (c.diameter_px > std::min(width, height))
        return {"diameter " + number(c.diameter_px) + " px is more than the " + image + "'s shorter side: no micro-image fits in it",
                c.source.diameter_line};
    // Lens (0,0) only numbers the lattice, and a frame cropped from a larger one keeps the
    // lattice with lens (0,0) off the crop (its offset moved by the crop's shift). An offset of a
    // million pixels is a wrong unit or a corrupt file, not a crop.
    constexpr double kMaxOffsetPx = 1e6;
    if (!(std::abs(c.offset_px.x) <= kMaxOffsetPx) || !(std::abs(c.offset_px.y) <= kMaxOffsetPx))
        return {"offset (" + number(c.offset_px.x) + ", " + number(c.offset_px.y) + ") px: a coordinate beyond +-" + number(kMaxOffsetPx) +
                    " px puts lens (0,0) farther from the centre of the " + image + " than any sensor is wide (is it in px?)",
                c.source.offset_line};
    // The geometry is built only where it may be needed: small micro-images, or a frame that
    // holds few of them (under two across its shorter side).
    const bool tiny_micro_images = usable_radius_px(c) < std::sqrt(0.5);
    if (!tiny_micro_images && c.diameter_px * 2.0 <= std::min(width, height)) return {};
    const MlaGeometry g = compute_mla_geometry(LensLattice(c, width, height), c, width, height);
    std::vector<bool> lens_has_valid(g.lenses.size(), false);
    for (std::size_t p = 0; p < g.valid.data.size(); ++p)
        if (g.valid.data[p] != 0) lens_has_valid[static_cast<std::size_t>(g.lens_of_pixel.data[p])] = true;
    const auto micro_images = std::count(lens_has_valid.begin(), lens_has_valid.end(), true);
    // Eq. 12 keeps the pixels within r_L - b_mu of their lens centre: a usable radius under half
    // a pixel diagonal may hold no pixel centre, and the depth map would be empty without a word.
    if (tiny_micro_images && micro_images == 0)
        return {small_micro_images(c, "hold no pixel centre: the depth map would be empty"), c.source.lens_border_line};
    // A pixel is matched in the micro-images of neighbouring lenses (Section 4): with one, there is none.
    // Named at the lens border when that is what leaves the micro-images so small.
    if (micro_images < 2)
        return {"diameter " + number(c.diameter_px) + " px leaves the " + image + " with the valid pixels of " +
                    (micro_images == 0 ? "no micro-image" : "one micro-image") + ": no pixel has another micro-image to be matched in",
                tiny_micro_images ? c.source.lens_border_line : c.source.diameter_line};
    return {};
}

std::string calibration_warning(const Calibration& c, const std::string& file) {
    if (usable_radius_px(c) >= 0.5) return "";
    return located(file, c.source.lens_border_line,
                   small_micro_images(c, "hold at most their centre pixel; no candidate of another micro-image (Eq. 15, "
                                         "at least 1 px from its centre) lies in one, so the depth map will be empty"));
}

}  // namespace plensim
