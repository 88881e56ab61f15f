idem_tool(analyze SOURCES main.cpp DEPENDS idem::analysis)
