// The table-driven option parser of cli.h (the reason it is ours and not CLI11 is at the top of cli.h).
#include "cli.h"

#include <ctime>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace intentbody::cli {

namespace {

std::string number_text(double x) {  // the range in messages and --help
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", x);
    return buf;
}

// The shortest text that reads back as exactly `x` (a default shown in --help is the one used).
std::string exact_text(double x) {
    char buf[40];
    if (x == std::floor(x) && std::fabs(x) < 1e15) {  // "30", not "3e+01"
        std::snprintf(buf, sizeof buf, "%.0f", x);
        return buf;
    }
    for (int digits = 1; digits <= 17; ++digits) {
        std::snprintf(buf, sizeof buf, "%.*g", digits, x);
        if (std::strtod(buf, nullptr) == x) break;
    }
    return buf;
}

// "a, b or c"
std::string one_of(const std::vector<std::string>& words) {
    std::string s;
    for (size_t i = 0; i < words.size(); ++i) s += (i == 0 ? "" : i + 1 == words.size() ? " or " : ", ") + words[i];
    return s;
}

bool is_option_word(const std::string& a) {  // "-3" and "-.5" are values, "-" a word
    return a.size() > 1 && a[0] == '-' && !std::isdigit(static_cast<unsigned char>(a[1])) && a[1] != '.';
}

// Optimal string alignment distance: insertions, deletions, substitutions, adjacent swaps.
size_t edit_distance(const std::string& a, const std::string& b) {
    std::vector<std::vector<size_t>> d(a.size() + 1, std::vector<size_t>(b.size() + 1));
    for (size_t i = 0; i <= a.size(); ++i) d[i][0] = i;
    for (size_t j = 0; j <= b.size(); ++j) d[0][j] = j;
    for (size_t i = 1; i <= a.size(); ++i)
        for (size_t j = 1; j <= b.size(); ++j) {
            d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
            if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
        }
    return d[a.size()][b.size()];
}

std::string full_name(const Spec& spec, const Spec* parent) {
    return parent ? parent->name + " " + spec.name : spec.name;
}

// "eval --model MODEL.safetensors --data DIR [options]": the form made from the table.
std::string made_form(const Spec& spec, const Spec* parent) {
    std::string f = full_name(spec, parent);
    for (const auto& p : spec.positional) f += " " + p;
    bool optional = false;
    for (const auto& o : spec.options) {
        if (o.required) f += " " + o.name + " " + o.value;
        else optional = true;
    }
    return optional ? f + " [options]" : f;
}

std::vector<std::string> forms(const Spec& spec, const Spec* parent) {
    if (!spec.forms.empty()) return spec.forms;
    if (spec.subcommands.empty()) return {made_form(spec, parent)};
    std::vector<std::string> out;
    for (const auto& sub : spec.subcommands)
        for (const auto& f : forms(sub, &spec)) out.push_back(f);
    return out;
}

std::string option_lines(const std::vector<Option>& options) {
    auto left = [](const Option& o) {
        std::string s = "  " + o.name;
        if (o.type == Type::kChoice && o.value.empty()) {
            for (size_t i = 0; i < o.choices.size(); ++i) s += (i ? "|" : " ") + o.choices[i];
        } else if (!o.value.empty()) {
            s += " " + o.value;
        }
        return s;
    };
    size_t col = 0;
    for (const auto& o : options) col = std::max(col, left(o).size());
    col = std::min(col, size_t(28)) + 2;
    std::string out;
    for (const auto& o : options) {
        std::vector<std::string> notes;
        if (o.required) notes.push_back("required");
        if (o.type == Type::kInt || o.type == Type::kNumber)
            notes.push_back((o.type == Type::kInt ? std::to_string((long long)o.lo) : number_text(o.lo)) + " to " +
                            (o.type == Type::kInt ? std::to_string((long long)o.hi) : number_text(o.hi)));
        if (o.default_text) notes.push_back("default " + *o.default_text);
        if (!o.default_note.empty()) notes.push_back("default: " + o.default_note);
        std::string help = o.help;
        if (!notes.empty()) {
            help += " (";
            for (size_t i = 0; i < notes.size(); ++i) help += (i ? "; " : "") + notes[i];
            help += ")";
        }
        std::string l = left(o);
        if (l.size() + 2 > col) l.append(1, '\n').append(col, ' ');
        else l.resize(col, ' ');
        for (char c : help) {
            l += c;
            if (c == '\n') l.append(col, ' ');
        }
        out += l + "\n";
    }
    return out;
}

void set_value(const Option& o, const std::string& value, std::string* text, double* number, long long* integer) {
    *text = value;
    switch (o.type) {
        case Type::kFlag:
        case Type::kText:
            break;
        case Type::kChoice:
            if (std::find(o.choices.begin(), o.choices.end(), value) == o.choices.end())
                throw UsageError(o.name + " is '" + value + "', expected " + one_of(o.choices));
            break;
        case Type::kInt:
            *integer = parse_int(value, o.name, (long long)o.lo, (long long)o.hi);
            *number = double(*integer);
            break;
        case Type::kNumber:
            *number = parse_number(value, o.name, o.lo, o.hi);
            break;
    }
}

std::string unknown_option(const std::string& name, const Spec& spec, const Spec* parent) {
    std::vector<std::string> known;
    for (const auto& o : spec.options) known.push_back(o.name);
    std::string msg = "unknown option " + name;
    if (known.empty()) return msg + " (" + full_name(spec, parent) + " takes no options)";
    known.push_back("--help");
    const std::string c = closest(name, known);
    if (!c.empty()) return msg + " (did you mean " + c + "?)";
    known.pop_back();
    std::string list;
    for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
    return msg + " (known: " + list + ")";
}

}  // namespace

Option Option::fallback_number(double x) const {
    Option o = *this;
    if (type == Type::kInt && x == std::floor(x)) o.default_text = std::to_string((long long)x);
    else if (type == Type::kNumber) o.default_text = exact_text(x);
    else throw std::logic_error(name + ": a numeric default for an option that is not a number");
    return o;
}

Option Option::fallback(const std::string& x) const {
    if (type == Type::kFlag) throw std::logic_error(name + ": a flag has no default");
    Option o = *this;
    o.default_text = x;
    return o;
}

Option Option::otherwise(std::string note) const {
    Option o = *this;
    o.default_note = std::move(note);
    return o;
}

Option Option::needed() const {
    Option o = *this;
    o.required = true;
    return o;
}

Option flag(std::string name, std::string help) {
    Option o;
    o.name = std::move(name);
    o.help = std::move(help);
    return o;
}

Option text(std::string name, std::string value, std::string help) {
    Option o = flag(std::move(name), std::move(help));
    o.type = Type::kText;
    o.value = std::move(value);
    return o;
}

Option choice(std::string name, std::vector<std::string> choices, std::string help) {
    Option o = flag(std::move(name), std::move(help));
    o.type = Type::kChoice;
    o.choices = std::move(choices);
    return o;
}

Option integer(std::string name, std::string value, long long lo, long long hi, std::string help) {
    Option o = text(std::move(name), std::move(value), std::move(help));
    o.type = Type::kInt;
    o.lo = double(lo);
    o.hi = double(hi);
    return o;
}

Option number(std::string name, std::string value, double lo, double hi, std::string help) {
    Option o = text(std::move(name), std::move(value), std::move(help));
    o.type = Type::kNumber;
    o.lo = lo;
    o.hi = hi;
    return o;
}

void check_table(const Spec& spec) {
    for (size_t i = 0; i < spec.options.size(); ++i) {
        const Option& o = spec.options[i];
        const std::string where = "intentbody " + spec.name + " option " + o.name + ": ";
        if (o.name.rfind("--", 0) != 0 || o.name.size() < 3 || o.name.find('=') != std::string::npos)
            throw std::logic_error(where + "expected a name like --word");
        for (size_t j = 0; j < i; ++j)
            if (spec.options[j].name == o.name) throw std::logic_error(where + "declared twice");
        if (o.required && (o.default_text || !o.default_note.empty()))
            throw std::logic_error(where + "required and with a default");
        if (o.default_text && !o.default_note.empty()) throw std::logic_error(where + "a default and a note instead of one");
        if (o.type != Type::kFlag && o.type != Type::kChoice && o.value.empty())
            throw std::logic_error(where + "expected the name of its value for --help");
        if (o.default_text) {
            std::string text;
            double number = 0;
            long long integer = 0;
            try {
                set_value(o, *o.default_text, &text, &number, &integer);
            } catch (const UsageError& e) {
                throw std::logic_error(where + "the default " + e.what());
            }
        }
    }
    for (const auto& sub : spec.subcommands) check_table(sub);
}

std::string help_text(const Spec& spec) {
    const auto f = forms(spec, nullptr);
    std::string out;
    for (size_t i = 0; i < f.size(); ++i) out += (i == 0 ? "usage: intentbody " : "       intentbody ") + f[i] + "\n";
    out += spec.about;
    if (!spec.options.empty()) out += "options:\n" + option_lines(spec.options);
    for (const auto& sub : spec.subcommands) {
        if (sub.about.empty() && sub.options.empty()) continue;
        out += spec.name + " " + sub.name + ":\n" + sub.about + option_lines(sub.options);
    }
    return out;
}

const Parsed::Value& Parsed::at(const std::string& name, Type type) const {
    const auto it = values_.find(name);
    if (it == values_.end())
        throw std::logic_error("the command reads option " + name + ", which its table does not declare");
    const Type t = it->second.option->type;
    const bool ok = t == type || (type == Type::kText && t == Type::kChoice) || (type == Type::kNumber && t == Type::kInt);
    if (!ok) throw std::logic_error("the command reads option " + name + " as another type than its table declares");
    return it->second;
}

bool Parsed::given(const std::string& name) const {
    const auto it = values_.find(name);
    if (it == values_.end())
        throw std::logic_error("the command reads option " + name + ", which its table does not declare");
    return it->second.given;
}

bool Parsed::flag(const std::string& name) const { return at(name, Type::kFlag).given; }

std::string Parsed::text(const std::string& name) const { return at(name, Type::kText).text; }

long long Parsed::integer(const std::string& name) const {
    const Value& v = at(name, Type::kInt);
    if (!v.present) throw std::logic_error(name + " has no default and was not given (check given() first)");
    return v.integer;
}

double Parsed::number(const std::string& name) const {
    const Value& v = at(name, Type::kNumber);
    if (!v.present) throw std::logic_error(name + " has no default and was not given (check given() first)");
    return v.number;
}

Parsed parse(const Spec& spec, const Args& args) {
    Parsed p;
    p.args_ = args;
    const Spec* s = &spec;
    const Spec* parent = nullptr;
    size_t i = 0;
    if (!spec.subcommands.empty()) {
        std::vector<std::string> names;
        for (const auto& sub : spec.subcommands) names.push_back(sub.name);
        if (args.empty() || is_option_word(args[0])) usage_error(std::string("expected ") + one_of(names) + " first");
        const auto it = std::find_if(spec.subcommands.begin(), spec.subcommands.end(),
                                     [&](const Spec& sub) { return sub.name == args[0]; });
        if (it == spec.subcommands.end()) {
            const std::string c = closest(args[0], names);
            usage_error("unknown subcommand '" + args[0] + "' (" + (c.empty() ? std::string("expected ") + one_of(names) : "did you mean " + c + "?") + ")");
        }
        p.sub_ = args[0];
        parent = s;
        s = &*it;
        i = 1;
    }
    for (const auto& o : s->options) p.values_[o.name].option = &o;
    for (; i < args.size(); ++i) {
        const std::string& a = args[i];
        if (!is_option_word(a)) {
            p.positional_.push_back(a);
            continue;
        }
        const size_t eq = a.rfind("--", 0) == 0 ? a.find('=') : std::string::npos;
        const std::string name = a.substr(0, eq);
        const auto it = p.values_.find(name);
        if (it == p.values_.end()) throw UsageError(unknown_option(name, *s, parent));
        Parsed::Value& v = it->second;
        const Option& o = *v.option;
        if (v.given) throw UsageError(name + " is given twice");
        v.given = v.present = true;
        if (o.type == Type::kFlag) {
            if (eq != std::string::npos) throw UsageError(name + " takes no value");
            continue;
        }
        std::string value;
        if (eq != std::string::npos) {
            value = a.substr(eq + 1);
        } else {
            // "--name --other" or "--name" last: the value is missing (it is not "--other").
            if (i + 1 >= args.size() || args[i + 1].rfind("--", 0) == 0) throw UsageError(name + ": expected a value after it");
            value = args[++i];
        }
        if (value.empty()) throw UsageError(name + ": expected a value after it");
        set_value(o, value, &v.text, &v.number, &v.integer);
    }
    if (p.positional_.size() > s->positional.size())
        throw UsageError("unexpected argument '" + p.positional_[s->positional.size()] + "'");
    if (p.positional_.size() < s->positional.size()) usage_error("expected " + s->positional[p.positional_.size()]);
    for (auto& [name, v] : p.values_) {
        const Option& o = *v.option;
        if (o.required && !v.given) usage_error("expected " + o.name + " " + o.value);
        if (!v.given && o.default_text) {
            set_value(o, *o.default_text, &v.text, &v.number, &v.integer);  // check_table() found it valid
            v.present = true;
        }
    }
    return p;
}

void usage_error(const std::string& message) { throw UsageError(message, true); }

long long parse_int(const std::string& value, const std::string& what, long long lo, long long hi) {
    errno = 0;
    char* end = nullptr;
    const long long x = value.empty() ? 0 : std::strtoll(value.c_str(), &end, 10);
    if (value.empty() || end != value.c_str() + value.size() || errno == ERANGE || x < lo || x > hi)
        throw UsageError(what + " is '" + value + "', expected a whole number from " + std::to_string(lo) + " to " +
                         std::to_string(hi));
    return x;
}

double parse_number(const std::string& value, const std::string& what, double lo, double hi) {
    errno = 0;
    char* end = nullptr;
    const double x = value.empty() ? 0.0 : std::strtod(value.c_str(), &end);
    if (value.empty() || end != value.c_str() + value.size() || !std::isfinite(x) || !(x >= lo && x <= hi))
        throw UsageError(what + " is '" + value + "', expected a number from " + number_text(lo) + " to " +
                         number_text(hi));
    return x;
}

std::string closest(const std::string& word, const std::vector<std::string>& known) {
    auto core = [](const std::string& s) { return s.substr(std::min(s.find_first_not_of('-'), s.size())); };
    const std::string w = core(word);
    std::string best;
    size_t best_d = std::string::npos;
    for (const auto& k : known) {
        const std::string c = core(k);
        size_t d = edit_distance(w, c);
        if (w.size() >= 3 && c.rfind(w, 0) == 0) d = std::min(d, size_t(1));  // a prefix: "--smooth"
        if (d <= std::max<size_t>(2, c.size() / 3) && d < best_d) best_d = d, best = k;
    }
    return best;
}

std::string utc_now() {
    const std::time_t t = std::time(nullptr);
    char buf[32];
    std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
    return buf;
}

}  // namespace intentbody::cli
