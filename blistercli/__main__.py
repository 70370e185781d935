from blistercli.commands.main import entry

entry()
