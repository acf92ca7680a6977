#include <clbc/io/summary.h>

#include <cmath>
#include <cstdio>
#include <sstream>

namespace clbc::io
{
  namespace
  {
    std::string
    number(const double v)
    {
      if (!std::isfinite(v))
        return "null";
      char buf[32];
      std::snprintf(buf, sizeof(buf), "%.10g", v);
      return buf;
    }
  } // namespace

  std::string
  json_string(const std::string &s)
  {
    std::string r = "\"";
    for (const char c : s)
      switch (c)
        {
          case '"':
            r += "\\\"";
            break;
          case '\\':
            r += "\\\\";
            break;
          case '\n':
            r += "\\n";
            break;
          case '\t':
            r += "\\t";
            break;
          default:
            if (static_cast<unsigned char>(c) < 0x20)
              {
                char buf[8];
                std::snprintf(buf, sizeof(buf), "\\u%04x", c);
                r += buf;
              }
            else
              r += c;
        }
    return r + "\"";
  }

  Json::Item &
  Json::slot(const std::string &key)
  {
    for (auto &i : items)
      if (i.key == key)
        return i;
    items.push_back({key, "", nullptr});
    return items.back();
  }

  Json &
  Json::set(const std::string &k, double v)
  {
    slot(k).text = number(v);
    return *this;
  }
  Json &
  Json::set(const std::string &k, int v)
  {
    slot(k).text = std::to_string(v);
    return *this;
  }
  Json &
  Json::set(const std::string &k, unsigned int v)
  {
    slot(k).text = std::to_string(v);
    return *this;
  }
  Json &
  Json::set(const std::string &k, bool v)
  {
    slot(k).text = v ? "true" : "false";
    return *this;
  }
  Json &
  Json::set(const std::string &k, const std::string &v)
  {
    slot(k).text = json_string(v);
    return *this;
  }
  Json &
  Json::set(const std::string &k, const char *v)
  {
    return set(k, std::string(v));
  }

  Json &
  Json::set(const std::string &k, const std::vector<double> &v)
  {
    std::string t = "[";
    for (unsigned int i = 0; i < v.size(); ++i)
      t += (i ? ", " : "") + number(v[i]);
    slot(k).text = t + "]";
    return *this;
  }

  Json &
  Json::set(const std::string &k, const std::vector<std::string> &v)
  {
    std::string t = "[";
    for (unsigned int i = 0; i < v.size(); ++i)
      t += (i ? ", " : "") + json_string(v[i]);
    slot(k).text = t + "]";
    return *this;
  }

  Json &
  Json::object(const std::string &k)
  {
    Item &i = slot(k);
    if (!i.child)
      i.child = std::make_unique<Json>();
    return *i.child;
  }

  std::string
  Json::dump(const int indent) const
  {
    const std::string  pad(indent + 2, ' ');
    std::ostringstream o;
    o << "{\n";
    for (unsigned int n = 0; n < items.size(); ++n)
      {
        o << pad << json_string(items[n].key) << ": ";
        if (items[n].child)
          o << items[n].child->dump(indent + 2);
        else
          o << items[n].text;
        o << (n + 1 < items.size() ? ",\n" : "\n");
      }
    o << std::string(indent, ' ') << "}";
    return o.str();
  }
} // namespace clbc::io
