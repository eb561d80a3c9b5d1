# The QA bot's web services (irobotics/apps/services.py): each provider's default base URL. A provider's own
# settings override them (RobotConfig(providers={"weather": {"url": ...}}), or the web app's --config FILE).
user_agent: "irobotics-social-robot/0.1 (QA bot; https://www.openstreetmap.org/copyright)"
weather:
  url: https://api.open-meteo.com/v1/forecast  # Open-Meteo's forecast API, no key
news:  # RSS 2.0 feeds: the general one (world) and one per topic word
  world: https://feeds.bbci.co.uk/news/world/rss.xml
  technology: https://feeds.bbci.co.uk/news/technology/rss.xml
  science: https://feeds.bbci.co.uk/news/science_and_environment/rss.xml
  business: https://feeds.bbci.co.uk/news/business/rss.xml
  health: https://feeds.bbci.co.uk/news/health/rss.xml
  entertainment: https://feeds.bbci.co.uk/news/entertainment_and_arts/rss.xml
  sport: https://feeds.bbci.co.uk/sport/rss.xml
map:
  url: https://www.openstreetmap.org  # the links a map answer gives
  geocoder: https://nominatim.openstreetmap.org/search  # places the offline city data lacks
