<?xml version="1.0"?>
<!DOCTYPE fmiModelDescription [<!ENTITY x SYSTEM "file:///etc/passwd">]>
<fmiModelDescription fmiVersion="2.0" modelName="&x;" guid="{1}"><CoSimulation modelIdentifier="m"/><ModelVariables/></fmiModelDescription>
